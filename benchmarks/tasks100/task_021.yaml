# Random task 21 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_021.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.3 s with torques at
# most 50 % of the limits, replayed open-loop as 166 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0265 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.3892, -0.2117, -0.8522]}
goal: {end_effector: [0.08636, -0.32382], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.0157, -0.4608], size: [0.0202, 0.0203], angle: 0.6962}
  - box: {center: [-0.0866, -0.4629], size: [0.0381, 0.0316], angle: 0.1515}
  - box: {center: [-0.2364, -0.2763], size: [0.0696, 0.0747], angle: 1.4802}
task:
  generator: ffplanner tasks
  seed: 0
  index: 21
  witness: task_021.witness.json
  duration_s: 8.3
  via_q: [2.3163, -2.0291]
  end_q: [-1.315182, -0.9514, 1.8549]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
