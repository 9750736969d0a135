# Random task 31 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_031.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.25 s with torques at
# most 50 % of the limits, replayed open-loop as 85 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0266 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.8061, 1.3429, -2.2485]}
goal: {end_effector: [0.33648, -0.28031], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.334, -0.1006], size: [0.0284, 0.0267], angle: 1.6796}
task:
  generator: ffplanner tasks
  seed: 0
  index: 31
  witness: task_031.witness.json
  duration_s: 4.25
  via_q: [-0.6008, -2.0216]
  end_q: [0.056744, -0.6024, -0.6519]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
