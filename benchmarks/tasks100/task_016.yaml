# Random task 16 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_016.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.45 s with torques at
# most 50 % of the limits, replayed open-loop as 109 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0302 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-3.1333, -0.769, -0.5678]}
goal: {end_effector: [-0.31725, 0.07167], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3695, 0.2703], size: [0.0846, 0.0206], angle: 0.4754}
task:
  generator: ffplanner tasks
  seed: 0
  index: 16
  witness: task_016.witness.json
  duration_s: 5.45
  via_q: [-2.0937, 0.8187]
  end_q: [-3.377825, -0.9716, 1.9173]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
