# Random task 68 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_068.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.05 s with torques at
# most 50 % of the limits, replayed open-loop as 161 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0272 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.5683, -2.1647, 1.007]}
goal: {end_effector: [-0.01947, 0.17986], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3834, -0.2451], size: [0.0975, 0.0528], angle: 1.1901}
  - box: {center: [-0.1141, 0.4794], size: [0.1062, 0.0541], angle: 0.6007}
  - box: {center: [-0.1358, 0.3333], size: [0.0264, 0.0373], angle: 2.7474}
task:
  generator: ffplanner tasks
  seed: 0
  index: 68
  witness: task_068.witness.json
  duration_s: 8.05
  via_q: [1.1518, 0.7034]
  end_q: [-2.746323, -1.3125, -1.8865]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [2]
