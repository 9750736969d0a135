# Random task 6 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_006.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 10.15 s with torques at
# most 50 % of the limits, replayed open-loop as 203 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0247 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.9208, 0.2198, -1.3536]}
goal: {end_effector: [0.15385, -0.24854], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.1404, -0.4577], size: [0.0242, 0.0758], angle: 2.711}
  - box: {center: [0.2137, -0.4429], size: [0.0452, 0.0211], angle: 2.8518}
task:
  generator: ffplanner tasks
  seed: 0
  index: 6
  witness: task_006.witness.json
  duration_s: 10.15
  via_q: [2.1999, 0.9882]
  end_q: [-0.363268, -1.936, 1.9413]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
