# Random task 41 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_041.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.35 s with torques at
# most 50 % of the limits, replayed open-loop as 127 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0250 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.0864, 1.7817, 0.2569]}
goal: {end_effector: [0.38537, -0.04746], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.5043, -0.1979], size: [0.1003, 0.0355], angle: 0.1623}
  - box: {center: [0.4838, 0.0728], size: [0.0205, 0.0204], angle: 3.041}
task:
  generator: ffplanner tasks
  seed: 0
  index: 41
  witness: task_041.witness.json
  duration_s: 6.35
  via_q: [-0.5898, -1.6723]
  end_q: [0.903005, -1.7691, 0.965]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [1]
