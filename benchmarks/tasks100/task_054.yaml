# Random task 54 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_054.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.4 s with torques at
# most 50 % of the limits, replayed open-loop as 108 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0319 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.9631, 0.0543, -2.2593]}
goal: {end_effector: [-0.35021, -0.31922], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.2179, -0.3069], size: [0.039, 0.0202], angle: 0.2937}
  - box: {center: [0.2573, 0.3542], size: [0.0386, 0.1098], angle: 2.7917}
task:
  generator: ffplanner tasks
  seed: 0
  index: 54
  witness: task_054.witness.json
  duration_s: 5.4
  via_q: [-1.4358, -1.439]
  end_q: [-1.858956, -0.6985, 0.0442]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
