# Random task 1 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_001.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.9 s with torques at
# most 50 % of the limits, replayed open-loop as 98 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0306 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.3401, 0.3788, -0.8803]}
goal: {end_effector: [-0.27962, -0.01083], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3774, -0.2381], size: [0.0402, 0.0235], angle: 0.2861}
  - box: {center: [0.2531, 0.3983], size: [0.0354, 0.105], angle: 2.1939}
task:
  generator: ffplanner tasks
  seed: 0
  index: 1
  witness: task_001.witness.json
  duration_s: 4.9
  via_q: [-1.123, 0.9606]
  end_q: [-0.663434, -2.2162, -0.7859]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
