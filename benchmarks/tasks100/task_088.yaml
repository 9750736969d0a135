# Random task 88 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_088.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.15 s with torques at
# most 50 % of the limits, replayed open-loop as 123 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0261 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.6904, -1.9476, -1.2828]}
goal: {end_effector: [-0.32386, 0.22679], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.1697, 0.1647], size: [0.0237, 0.0204], angle: 1.4188}
  - box: {center: [-0.135, 0.5178], size: [0.1004, 0.0482], angle: 2.6637}
  - box: {center: [0.4048, 0.1584], size: [0.0783, 0.0568], angle: 0.877}
task:
  generator: ffplanner tasks
  seed: 0
  index: 88
  witness: task_088.witness.json
  duration_s: 6.15
  via_q: [-1.7801, -0.2559]
  end_q: [-4.629391, 0.5723, 1.0383]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
