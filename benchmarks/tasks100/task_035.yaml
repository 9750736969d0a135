# Random task 35 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_035.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.9 s with torques at
# most 50 % of the limits, replayed open-loop as 138 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0263 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.1365, -0.4854, 1.5774]}
goal: {end_effector: [0.16917, -0.16585], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4718, -0.1527], size: [0.0869, 0.0222], angle: 0.6845}
  - box: {center: [0.4591, -0.1118], size: [0.0245, 0.0212], angle: 0.8887}
task:
  generator: ffplanner tasks
  seed: 0
  index: 35
  witness: task_035.witness.json
  duration_s: 6.9
  via_q: [1.5979, -0.021]
  end_q: [0.293841, -0.4558, -2.022]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
