# Random task 8 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_008.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.7 s with torques at
# most 50 % of the limits, replayed open-loop as 134 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0272 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.1071, 1.9934, -0.8627]}
goal: {end_effector: [0.23605, -0.42997], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.2754, -0.3576], size: [0.0424, 0.0305], angle: 0.5285}
task:
  generator: ffplanner tasks
  seed: 0
  index: 8
  witness: task_008.witness.json
  duration_s: 6.7
  via_q: [-0.7924, -1.6784]
  end_q: [-1.015028, -0.1446, 0.1508]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
