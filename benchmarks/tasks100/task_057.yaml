# Random task 57 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_057.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.3 s with torques at
# most 50 % of the limits, replayed open-loop as 126 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0329 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.9068, 0.1896, 0.9193]}
goal: {end_effector: [0.11565, -0.33594], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.2893, -0.2519], size: [0.0739, 0.0875], angle: 1.9914}
  - box: {center: [0.2208, -0.3748], size: [0.0219, 0.0684], angle: 0.5852}
task:
  generator: ffplanner tasks
  seed: 0
  index: 57
  witness: task_057.witness.json
  duration_s: 6.3
  via_q: [0.5431, -2.0763]
  end_q: [0.09435, -1.1161, -0.98]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [1]
