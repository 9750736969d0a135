# Random task 3 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_003.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.4 s with torques at
# most 50 % of the limits, replayed open-loop as 108 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0296 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [0.2399, 0.177, -2.048]}
goal: {end_effector: [0.44533, -0.03315], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3396, 0.0381], size: [0.0243, 0.0324], angle: 0.1705}
  - box: {center: [0.1463, -0.458], size: [0.0779, 0.0774], angle: 1.0843}
task:
  generator: ffplanner tasks
  seed: 0
  index: 3
  witness: task_003.witness.json
  duration_s: 5.4
  via_q: [-1.7065, -0.5699]
  end_q: [0.639425, -1.1737, 0.5573]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
