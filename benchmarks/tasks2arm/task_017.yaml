# Random task 17 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_017.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.15 s with torques at
# most 50 % of the limits, replayed open-loop as 163 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0360 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [2.3667, 1.4592, -1.5926, 1.2056, -0.2575]}
goal: {end_effector: {a3: [-0.36326, -0.21919], b3: [0.38829, -0.1951]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.5705, -0.0458], size: [0.0635, 0.0776], angle: 2.8152}
task:
  generator: ffplanner tasks
  seed: 0
  index: 17
  witness: task_017.witness.json
  duration_s: 8.15
  via_q: [-1.0169, 1.0526, 0.4339, -0.3349]
  end_q: [3.855249, -0.8588, 1.595, -2.0621, 0.8641]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
