# Random task 7 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_007.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 10.25 s with torques at
# most 50 % of the limits, replayed open-loop as 205 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0264 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [-2.9657, -0.47, 0.2337, -2.0729, -1.2468]}
goal: {end_effector: {a3: [-0.46615, 0.27407], b3: [0.41051, -0.07226]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.5275, -0.278], size: [0.0514, 0.0282], angle: 1.5959}
  - box: {center: [0.51, -0.2289], size: [0.0247, 0.0236], angle: 1.9298}
  - box: {center: [0.4654, -0.1212], size: [0.0225, 0.0229], angle: 1.6943}
task:
  generator: ffplanner tasks
  seed: 0
  index: 7
  witness: task_007.witness.json
  duration_s: 10.25
  via_q: [1.7291, -1.4746, 1.0826, 1.3938]
  end_q: [-4.379052, 0.561, 0.6967, 0.9043, 1.2908]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
