# Random task 73 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_073.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.15 s with torques at
# most 50 % of the limits, replayed open-loop as 163 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0280 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.4771, -0.2506, 1.4884]}
goal: {end_effector: [-0.25992, -0.0682], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.2808, -0.336], size: [0.0319, 0.0292], angle: 0.7379}
  - box: {center: [-0.3636, -0.334], size: [0.0368, 0.0365], angle: 2.7564}
  - box: {center: [0.1658, 0.3536], size: [0.0741, 0.0833], angle: 1.2139}
task:
  generator: ffplanner tasks
  seed: 0
  index: 73
  witness: task_073.witness.json
  duration_s: 8.15
  via_q: [-1.4966, 1.794]
  end_q: [-2.456676, 0.4732, -2.1733]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
