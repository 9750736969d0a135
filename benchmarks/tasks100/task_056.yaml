# Random task 56 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_056.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.35 s with torques at
# most 50 % of the limits, replayed open-loop as 147 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0291 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.2399, -0.5464, 0.7684]}
goal: {end_effector: [0.2486, 0.21405], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3139, 0.3895], size: [0.0434, 0.0275], angle: 1.4857}
  - box: {center: [0.3377, 0.3219], size: [0.0237, 0.033], angle: 2.1743}
  - box: {center: [-0.4329, 0.0698], size: [0.0526, 0.0856], angle: 2.7465}
task:
  generator: ffplanner tasks
  seed: 0
  index: 56
  witness: task_056.witness.json
  duration_s: 7.35
  via_q: [-2.0969, -0.2387]
  end_q: [1.256641, 0.1575, -1.771]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
