# Random task 4 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_004.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 15.75 s with torques at
# most 50 % of the limits, replayed open-loop as 315 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0279 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [-1.7053, -0.4244, -0.2532, 1.2886, -1.332]}
goal: {end_effector: {a3: [0.05221, -0.3658], b3: [-0.11507, 0.41136]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.1588, 0.4901], size: [0.0247, 0.0206], angle: 1.3734}
  - box: {center: [-0.1779, 0.3832], size: [0.0203, 0.0201], angle: 1.5254}
task:
  generator: ffplanner tasks
  seed: 0
  index: 4
  witness: task_004.witness.json
  duration_s: 15.75
  via_q: [0.5178, -0.7097, -2.3107, -0.2855]
  end_q: [-2.66149, 0.8998, 1.5511, 1.4188, 0.749]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
