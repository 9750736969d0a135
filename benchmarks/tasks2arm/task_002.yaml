# Random task 2 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_002.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 13.75 s with torques at
# most 50 % of the limits, replayed open-loop as 275 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0282 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [-0.8954, 0.6447, -2.0621, 2.1025, 1.1715]}
goal: {end_effector: {a3: [0.22252, 0.27667], b3: [-0.32128, 0.00828]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.2307, 0.2746], size: [0.0381, 0.0306], angle: 1.1873}
  - box: {center: [0.2883, -0.3622], size: [0.0322, 0.0454], angle: 2.8891}
  - box: {center: [0.5894, -0.2841], size: [0.032, 0.1095], angle: 2.6467}
task:
  generator: ffplanner tasks
  seed: 0
  index: 2
  witness: task_002.witness.json
  duration_s: 13.75
  via_q: [-1.9609, 0.0435, 0.6782, 0.9024]
  end_q: [-0.705498, 2.2278, -0.2723, -0.1813, 2.1056]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
