# Random task 79 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_079.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.65 s with torques at
# most 50 % of the limits, replayed open-loop as 93 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0291 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.5369, 0.319, 1.7035]}
goal: {end_effector: [0.12583, -0.46472], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.2554, -0.3656], size: [0.0596, 0.0299], angle: 0.1233}
  - box: {center: [0.2526, -0.3111], size: [0.0434, 0.0365], angle: 1.1288}
  - box: {center: [0.2732, -0.266], size: [0.0639, 0.0262], angle: 2.6115}
task:
  generator: ffplanner tasks
  seed: 0
  index: 79
  witness: task_079.witness.json
  duration_s: 4.65
  via_q: [-1.4094, 2.0365]
  end_q: [-0.939352, -0.3548, -0.204]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
