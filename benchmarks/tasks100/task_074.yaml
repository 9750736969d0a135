# Random task 74 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_074.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6 s with torques at most
# 50 % of the limits, replayed open-loop as 120 piecewise-constant controls of 0.05 s (RK4, dt =
# 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at rest
# (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along the
# witness (clearance 0.0291 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.5429, -1.7412, -0.3945]}
goal: {end_effector: [-0.14323, -0.3122], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.4512, -0.1981], size: [0.022, 0.0517], angle: 2.2104}
  - box: {center: [-0.4107, -0.2401], size: [0.0295, 0.0362], angle: 1.2332}
  - box: {center: [-0.3488, -0.2755], size: [0.0318, 0.0283], angle: 1.3022}
task:
  generator: ffplanner tasks
  seed: 0
  index: 74
  witness: task_074.witness.json
  duration_s: 6.0
  via_q: [0.2662, 2.2454]
  end_q: [-3.919858, 2.2831, -0.2349]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
