# Random task 76 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_076.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8 s with torques at most
# 50 % of the limits, replayed open-loop as 160 piecewise-constant controls of 0.05 s (RK4, dt =
# 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at rest
# (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along the
# witness (clearance 0.0270 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.1098, 0.932, -0.0302]}
goal: {end_effector: [0.0568, -0.2704], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.2162, 0.4611], size: [0.0501, 0.0841], angle: 1.5718}
  - box: {center: [-0.0165, -0.3279], size: [0.0222, 0.0204], angle: 1.7377}
  - box: {center: [-0.3229, -0.3251], size: [0.0963, 0.0325], angle: 0.966}
task:
  generator: ffplanner tasks
  seed: 0
  index: 76
  witness: task_076.witness.json
  duration_s: 8.0
  via_q: [1.9547, 1.2461]
  end_q: [-1.331179, -1.2017, 2.2087]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [1]
