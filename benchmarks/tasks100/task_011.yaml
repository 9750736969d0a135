# Random task 11 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_011.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6 s with torques at most
# 50 % of the limits, replayed open-loop as 120 piecewise-constant controls of 0.05 s (RK4, dt =
# 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at rest
# (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along the
# witness (clearance 0.0249 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.3762, -1.0402, 2.0031]}
goal: {end_effector: [0.21358, -0.35219], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3142, -0.372], size: [0.0202, 0.02], angle: 1.9526}
task:
  generator: ffplanner tasks
  seed: 0
  index: 11
  witness: task_011.witness.json
  duration_s: 6.0
  via_q: [-1.0951, -0.9349]
  end_q: [-0.331219, -0.3554, -1.0291]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
