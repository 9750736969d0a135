# Random task 5 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_005.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.35 s with torques at
# most 50 % of the limits, replayed open-loop as 127 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0301 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [2.3472, 0.9543, -0.1716, 0.518, 1.5199]}
goal: {end_effector: {a3: [-0.50597, 0.26918], b3: [0.4036, -0.17852]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.5733, 0.1755], size: [0.0225, 0.0229], angle: 1.7235}
  - box: {center: [0.575, -0.0011], size: [0.0277, 0.0592], angle: 0.3006}
  - box: {center: [0.6027, -0.1001], size: [0.038, 0.0355], angle: 2.0033}
task:
  generator: ffplanner tasks
  seed: 0
  index: 5
  witness: task_005.witness.json
  duration_s: 6.35
  via_q: [-1.2561, 0.6745, -1.3174, 0.3142]
  end_q: [2.960585, -0.2704, -0.4467, 0.5843, -1.8972]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
