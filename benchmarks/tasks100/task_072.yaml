# Random task 72 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_072.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.7 s with torques at
# most 50 % of the limits, replayed open-loop as 114 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0277 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.818, -1.2123, 1.06]}
goal: {end_effector: [0.21987, 0.18884], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.1751, 0.4346], size: [0.0403, 0.0261], angle: 0.3221}
  - box: {center: [0.2312, 0.3766], size: [0.0584, 0.0834], angle: 3.0185}
task:
  generator: ffplanner tasks
  seed: 0
  index: 72
  witness: task_072.witness.json
  duration_s: 5.7
  via_q: [-2.3488, 1.2]
  end_q: [1.962423, -0.7898, -1.5828]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
