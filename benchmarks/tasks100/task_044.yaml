# Random task 44 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_044.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.55 s with torques at
# most 50 % of the limits, replayed open-loop as 111 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0267 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [2.8829, -1.3882, -1.2973]}
goal: {end_effector: [-0.25393, 0.27496], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.1577, 0.4628], size: [0.0215, 0.0278], angle: 0.6784}
task:
  generator: ffplanner tasks
  seed: 0
  index: 44
  witness: task_044.witness.json
  duration_s: 5.55
  via_q: [1.1017, -0.84]
  end_q: [1.444253, 0.4793, 1.2369]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
