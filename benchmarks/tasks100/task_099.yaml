# Random task 99 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_099.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.45 s with torques at
# most 50 % of the limits, replayed open-loop as 169 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0267 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.9818, 1.2651, -2.13]}
goal: {end_effector: [0.18964, 0.12272], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3135, -0.0118], size: [0.0225, 0.0206], angle: 1.0003}
task:
  generator: ffplanner tasks
  seed: 0
  index: 99
  witness: task_099.witness.json
  duration_s: 8.45
  via_q: [-0.9846, 1.9713]
  end_q: [-1.688512, 1.803, 1.3999]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
