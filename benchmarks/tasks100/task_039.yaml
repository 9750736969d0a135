# Random task 39 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_039.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.1 s with torques at
# most 50 % of the limits, replayed open-loop as 122 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0282 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.6088, 1.6042, -0.5191]}
goal: {end_effector: [-0.32008, 0.33316], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3742, 0.2609], size: [0.0413, 0.0484], angle: 1.7915}
  - box: {center: [-0.1916, -0.3663], size: [0.0357, 0.1117], angle: 0.9823}
task:
  generator: ffplanner tasks
  seed: 0
  index: 39
  witness: task_039.witness.json
  duration_s: 6.1
  via_q: [1.9474, -1.8335]
  end_q: [3.036742, -0.9356, 0.1356]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
