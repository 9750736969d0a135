# Random task 86 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_086.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5 s with torques at most
# 50 % of the limits, replayed open-loop as 100 piecewise-constant controls of 0.05 s (RK4, dt =
# 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at rest
# (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along the
# witness (clearance 0.0282 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [0.1827, -0.0814, -0.4093]}
goal: {end_effector: [0.3419, -0.09528], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4411, -0.0955], size: [0.0358, 0.0284], angle: 2.7684}
  - box: {center: [0.3504, -0.1635], size: [0.0511, 0.0584], angle: 0.7955}
  - box: {center: [0.1218, -0.4282], size: [0.0312, 0.107], angle: 1.0405}
task:
  generator: ffplanner tasks
  seed: 0
  index: 86
  witness: task_086.witness.json
  duration_s: 5.0
  via_q: [1.1193, 0.196]
  end_q: [0.011404, 0.4796, -1.6881]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
