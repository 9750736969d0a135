# Random task 30 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_030.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.3 s with torques at
# most 50 % of the limits, replayed open-loop as 146 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0448 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.8684, -0.0911, 1.0153]}
goal: {end_effector: [-0.01415, 0.38838], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.1062, 0.4587], size: [0.0786, 0.0626], angle: 3.1336}
  - box: {center: [-0.206, 0.4558], size: [0.0851, 0.0385], angle: 0.1197}
  - box: {center: [0.2264, 0.4577], size: [0.1011, 0.0561], angle: 1.0467}
task:
  generator: ffplanner tasks
  seed: 0
  index: 30
  witness: task_030.witness.json
  duration_s: 7.3
  via_q: [-2.287, 0.8869]
  end_q: [2.355602, -0.3412, -1.2072]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
