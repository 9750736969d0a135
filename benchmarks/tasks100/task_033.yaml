# Random task 33 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_033.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7 s with torques at most
# 50 % of the limits, replayed open-loop as 140 piecewise-constant controls of 0.05 s (RK4, dt =
# 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at rest
# (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along the
# witness (clearance 0.0271 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.4699, 0.0841, 1.3345]}
goal: {end_effector: [-0.23171, 0.00858], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3216, -0.3816], size: [0.0457, 0.0334], angle: 1.4403}
  - box: {center: [-0.455, -0.1231], size: [0.0759, 0.0771], angle: 0.5728}
  - box: {center: [0.293, 0.3028], size: [0.0401, 0.0948], angle: 2.7629}
task:
  generator: ffplanner tasks
  seed: 0
  index: 33
  witness: task_033.witness.json
  duration_s: 7.0
  via_q: [-0.5532, 1.9909]
  end_q: [-0.957675, -1.7807, -1.3737]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
