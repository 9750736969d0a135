# Random task 58 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_058.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.35 s with torques at
# most 50 % of the limits, replayed open-loop as 167 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0277 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.9623, -0.6877, 2.1491]}
goal: {end_effector: [-0.18007, 0.45211], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.2142, 0.3922], size: [0.0238, 0.0209], angle: 2.0569}
  - box: {center: [-0.175, -0.333], size: [0.0472, 0.097], angle: 0.7856}
  - box: {center: [-0.223, 0.3381], size: [0.0219, 0.0202], angle: 1.4435}
task:
  generator: ffplanner tasks
  seed: 0
  index: 58
  witness: task_058.witness.json
  duration_s: 8.35
  via_q: [-1.0583, -1.7566]
  end_q: [1.715202, 0.1983, 0.1875]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 2]
