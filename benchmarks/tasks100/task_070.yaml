# Random task 70 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_070.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.95 s with torques at
# most 50 % of the limits, replayed open-loop as 99 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0287 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.4316, -1.7998, 2.0263]}
goal: {end_effector: [-0.3665, 0.10956], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.4726, 0.0687], size: [0.0226, 0.0227], angle: 1.076}
  - box: {center: [-0.4426, 0.1055], size: [0.0236, 0.0216], angle: 2.5344}
task:
  generator: ffplanner tasks
  seed: 0
  index: 70
  witness: task_070.witness.json
  duration_s: 4.95
  via_q: [0.552, 0.3608]
  end_q: [-3.350281, 0.6757, -1.528]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
