# Random task 51 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_051.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.6 s with torques at
# most 50 % of the limits, replayed open-loop as 172 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0290 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.3023, 1.8095, 1.6609]}
goal: {end_effector: [0.04296, 0.33502], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.2333, 0.1294], size: [0.0238, 0.0412], angle: 1.9427}
  - box: {center: [0.2656, 0.1808], size: [0.0433, 0.03], angle: 0.0821}
  - box: {center: [-0.2728, -0.3418], size: [0.1023, 0.0329], angle: 0.3661}
task:
  generator: ffplanner tasks
  seed: 0
  index: 51
  witness: task_051.witness.json
  duration_s: 8.6
  via_q: [2.0441, -1.964]
  end_q: [1.216018, -0.6165, 1.8147]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
