# Random task 3 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_003.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 9.05 s with torques at
# most 50 % of the limits, replayed open-loop as 181 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0287 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [1.7643, 0.1818, -0.104, 1.2105, -2.0755]}
goal: {end_effector: {a3: [-0.18903, 0.00591], b3: [-0.13035, -0.47146]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3459, 0.3433], size: [0.0746, 0.0865], angle: 1.3544}
  - box: {center: [-0.295, 0.4302], size: [0.0286, 0.0629], angle: 1.5614}
task:
  generator: ffplanner tasks
  seed: 0
  index: 3
  witness: task_003.witness.json
  duration_s: 9.05
  via_q: [1.7939, -1.7491, -0.7542, 2.0926]
  end_q: [1.857667, 1.233, 1.7997, -0.6375, -0.456]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
