# Random task 78 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_078.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.85 s with torques at
# most 50 % of the limits, replayed open-loop as 137 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0314 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [2.0336, 1.8928, -0.3124]}
goal: {end_effector: [-0.3018, 0.19987], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.4354, -0.1077], size: [0.0562, 0.0585], angle: 1.6095}
task:
  generator: ffplanner tasks
  seed: 0
  index: 78
  witness: task_078.witness.json
  duration_s: 6.85
  via_q: [-0.2405, 2.1963]
  end_q: [3.933422, -1.2168, -0.8563]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
