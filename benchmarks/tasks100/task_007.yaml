# Random task 7 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_007.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.65 s with torques at
# most 50 % of the limits, replayed open-loop as 133 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0272 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.3445, -1.5134, 1.2991]}
goal: {end_effector: [0.24672, 0.02438], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.2706, -0.2448], size: [0.0377, 0.0486], angle: 0.8172}
  - box: {center: [0.291, -0.1481], size: [0.0205, 0.0201], angle: 2.7563}
  - box: {center: [0.2619, -0.3189], size: [0.0306, 0.0233], angle: 1.6683}
task:
  generator: ffplanner tasks
  seed: 0
  index: 7
  witness: task_007.witness.json
  duration_s: 6.65
  via_q: [-1.1698, 2.2944]
  end_q: [-2.366226, 2.0791, 1.1217]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
