# Random task 66 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_066.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5 s with torques at most
# 50 % of the limits, replayed open-loop as 100 piecewise-constant controls of 0.05 s (RK4, dt =
# 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at rest
# (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along the
# witness (clearance 0.0269 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [2.728, 1.3499, 0.6597]}
goal: {end_effector: [-0.42501, -0.06983], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.387, -0.2828], size: [0.021, 0.0353], angle: 2.9664}
  - box: {center: [-0.287, -0.3265], size: [0.0271, 0.0674], angle: 2.5172}
  - box: {center: [-0.3449, -0.3141], size: [0.0453, 0.0484], angle: 2.7668}
task:
  generator: ffplanner tasks
  seed: 0
  index: 66
  witness: task_066.witness.json
  duration_s: 5.0
  via_q: [0.5318, 1.9794]
  end_q: [4.363282, -1.3209, 0.0734]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
