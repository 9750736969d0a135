# Random task 18 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_018.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.9 s with torques at
# most 50 % of the limits, replayed open-loop as 158 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0263 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [-1.8903, -0.2671, -1.0618, -0.4464, -0.3696]}
goal: {end_effector: {a3: [-0.14776, -0.32018], b3: [0.16074, -0.06116]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.0477, -0.377], size: [0.021, 0.021], angle: 1.8088}
task:
  generator: ffplanner tasks
  seed: 0
  index: 18
  witness: task_018.witness.json
  duration_s: 7.9
  via_q: [1.3208, -1.9579, -0.3132, 1.0169]
  end_q: [-1.478889, 0.346, -1.9811, -1.9097, -1.4077]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
