# Random task 2 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_002.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.05 s with torques at
# most 50 % of the limits, replayed open-loop as 141 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0269 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.703, -0.0963, -1.9909]}
goal: {end_effector: [-0.08079, 0.28191], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.0876, 0.4565], size: [0.0223, 0.033], angle: 1.8372}
  - box: {center: [-0.0162, 0.4345], size: [0.0202, 0.0229], angle: 0.2442}
  - box: {center: [-0.1083, 0.3422], size: [0.0229, 0.0247], angle: 2.5275}
task:
  generator: ffplanner tasks
  seed: 0
  index: 2
  witness: task_002.witness.json
  duration_s: 7.05
  via_q: [-1.9124, 0.0847]
  end_q: [0.997548, 0.2285, 1.8265]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
