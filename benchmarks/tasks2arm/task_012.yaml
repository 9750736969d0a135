# Random task 12 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_012.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.7 s with torques at
# most 50 % of the limits, replayed open-loop as 154 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0261 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [0.8206, -1.0004, -1.3756, -0.3236, 2.1931]}
goal: {end_effector: {a3: [0.35087, 0.13223], b3: [-0.22439, -0.28696]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4642, 0.0878], size: [0.0229, 0.0301], angle: 0.0229}
  - box: {center: [0.4296, -0.0858], size: [0.0436, 0.0715], angle: 1.9336}
  - box: {center: [0.4557, 0.0224], size: [0.0226, 0.0203], angle: 1.6103}
task:
  generator: ffplanner tasks
  seed: 0
  index: 12
  witness: task_012.witness.json
  duration_s: 7.7
  via_q: [-1.193, -1.8465, -0.2958, 1.4777]
  end_q: [-0.296486, 1.9706, -1.9968, 0.8513, 1.5316]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
