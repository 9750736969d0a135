# Random task 24 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_024.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.5 s with torques at
# most 50 % of the limits, replayed open-loop as 110 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0273 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.9248, 2.1255, 0.8786]}
goal: {end_effector: [0.36093, 0.11357], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3862, 0.2417], size: [0.0233, 0.0275], angle: 1.9175}
  - box: {center: [0.1265, 0.2929], size: [0.0203, 0.0286], angle: 0.0623}
  - box: {center: [0.1681, 0.294], size: [0.0202, 0.021], angle: 0.1681}
task:
  generator: ffplanner tasks
  seed: 0
  index: 24
  witness: task_024.witness.json
  duration_s: 5.5
  via_q: [0.7493, 1.6695]
  end_q: [1.363361, -1.8471, 1.0333]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
