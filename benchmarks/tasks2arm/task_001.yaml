# Random task 1 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_001.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.6 s with torques at
# most 50 % of the limits, replayed open-loop as 172 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0247 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [1.8625, 0.7937, 0.7075, 0.4061, -0.5105]}
goal: {end_effector: {a3: [-0.09695, 0.41343], b3: [0.29286, -0.28208]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3456, 0.4498], size: [0.0271, 0.0214], angle: 2.0482}
  - box: {center: [-0.0599, 0.5736], size: [0.0223, 0.0227], angle: 2.727}
task:
  generator: ffplanner tasks
  seed: 0
  index: 1
  witness: task_001.witness.json
  duration_s: 8.6
  via_q: [-1.501, 1.3491, 0.2505, 0.8563]
  end_q: [1.255888, 1.4118, -1.5636, 2.2137, -1.3554]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
