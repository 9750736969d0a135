# Random task 37 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_037.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 3.7 s with torques at
# most 50 % of the limits, replayed open-loop as 74 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0273 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [0.7975, 0.1689, -1.6394]}
goal: {end_effector: [0.27202, 0.35195], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4079, 0.2241], size: [0.0534, 0.0328], angle: 2.1049}
  - box: {center: [0.392, 0.2929], size: [0.0201, 0.0294], angle: 0.5905}
  - box: {center: [-0.0735, 0.2743], size: [0.0942, 0.0299], angle: 1.7399}
task:
  generator: ffplanner tasks
  seed: 0
  index: 37
  witness: task_037.witness.json
  duration_s: 3.7
  via_q: [1.0358, -0.8223]
  end_q: [0.617635, -0.0977, 0.9286]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
