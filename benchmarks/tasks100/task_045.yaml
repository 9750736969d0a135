# Random task 45 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_045.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.9 s with torques at
# most 50 % of the limits, replayed open-loop as 178 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0284 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.0618, -0.4062, -1.7493]}
goal: {end_effector: [0.1744, 0.2133], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4256, 0.2527], size: [0.0241, 0.0213], angle: 0.3654}
  - box: {center: [0.4367, 0.1785], size: [0.0275, 0.0244], angle: 1.5801}
task:
  generator: ffplanner tasks
  seed: 0
  index: 45
  witness: task_045.witness.json
  duration_s: 8.9
  via_q: [2.0025, 0.9958]
  end_q: [0.373631, -0.3262, 2.103]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
