# Random task 19 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_019.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 11.5 s with torques at
# most 50 % of the limits, replayed open-loop as 230 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0288 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [0.7183, -1.0991, -2.1096, 0.8121, 0.5538]}
goal: {end_effector: {a3: [0.46588, 0.25226], b3: [-0.10564, -0.23525]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.493, 0.1075], size: [0.0276, 0.0534], angle: 2.0121}
  - box: {center: [0.4939, 0.1614], size: [0.063, 0.0312], angle: 0.1722}
task:
  generator: ffplanner tasks
  seed: 0
  index: 19
  witness: task_019.witness.json
  duration_s: 11.5
  via_q: [-1.6229, 0.7536, -1.7823, -1.5479]
  end_q: [0.057514, 1.0384, -0.9954, 0.857, 2.1345]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
