# Random task 19 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_019.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.7 s with torques at
# most 50 % of the limits, replayed open-loop as 174 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0321 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.736, 0.5168, 0.8897]}
goal: {end_effector: [0.34453, -0.18563], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4265, -0.0946], size: [0.0563, 0.0312], angle: 2.1819}
  - box: {center: [-0.4109, 0.162], size: [0.0892, 0.0369], angle: 1.6138}
task:
  generator: ffplanner tasks
  seed: 0
  index: 19
  witness: task_019.witness.json
  duration_s: 8.7
  via_q: [-2.3226, 1.9625]
  end_q: [-0.772435, 1.1039, -1.4255]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
