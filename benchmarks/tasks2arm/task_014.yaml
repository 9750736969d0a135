# Random task 14 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_014.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 10.9 s with torques at
# most 50 % of the limits, replayed open-loop as 218 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0280 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [-1.088, 2.0164, -1.6719, -0.3691, 0.8587]}
goal: {end_effector: {a3: [0.38263, -0.43645], b3: [-0.41671, 0.32078]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3725, 0.4632], size: [0.0371, 0.0555], angle: 1.131}
  - box: {center: [-0.4, 0.4146], size: [0.0212, 0.0215], angle: 0.6643}
task:
  generator: ffplanner tasks
  seed: 0
  index: 14
  witness: task_014.witness.json
  duration_s: 10.9
  via_q: [-1.1264, 0.5723, 1.1397, 1.3345]
  end_q: [-1.153666, 0.5522, -0.4685, 1.2863, -1.1579]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
