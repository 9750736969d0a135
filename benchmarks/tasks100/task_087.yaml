# Random task 87 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_087.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.05 s with torques at
# most 50 % of the limits, replayed open-loop as 81 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0284 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.7899, 1.3236, 1.1968]}
goal: {end_effector: [-0.24615, -0.35806], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.0477, -0.4536], size: [0.0256, 0.0337], angle: 0.7229}
  - box: {center: [0.0525, -0.383], size: [0.0367, 0.0341], angle: 2.6136}
  - box: {center: [-0.0924, -0.4583], size: [0.0263, 0.0201], angle: 0.0442}
task:
  generator: ffplanner tasks
  seed: 0
  index: 87
  witness: task_087.witness.json
  duration_s: 4.05
  via_q: [-0.4264, 1.7949]
  end_q: [-1.158522, -1.1691, -0.1257]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
