# Random task 17 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_017.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.9 s with torques at
# most 50 % of the limits, replayed open-loop as 98 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0256 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [0.576, -0.3475, -2.2898]}
goal: {end_effector: [0.40249, 0.12369], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4092, -0.1012], size: [0.0218, 0.0227], angle: 0.1022}
task:
  generator: ffplanner tasks
  seed: 0
  index: 17
  witness: task_017.witness.json
  duration_s: 4.9
  via_q: [0.202, 0.0446]
  end_q: [0.536189, -0.9204, 1.1879]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
