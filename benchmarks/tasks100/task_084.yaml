# Random task 84 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_084.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.35 s with torques at
# most 50 % of the limits, replayed open-loop as 167 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0293 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [2.0963, 0.7917, 2.0166]}
goal: {end_effector: [-0.39692, 0.01033], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3156, -0.0999], size: [0.0435, 0.0257], angle: 0.2644}
  - box: {center: [-0.222, -0.3206], size: [0.0813, 0.0814], angle: 0.9113}
  - box: {center: [0.4074, 0.0561], size: [0.0699, 0.0727], angle: 2.0427}
task:
  generator: ffplanner tasks
  seed: 0
  index: 84
  witness: task_084.witness.json
  duration_s: 8.35
  via_q: [-0.6921, -1.9177]
  end_q: [1.759609, 1.7489, -0.2708]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
