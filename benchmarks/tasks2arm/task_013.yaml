# Random task 13 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_013.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.45 s with torques at
# most 50 % of the limits, replayed open-loop as 129 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0262 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [-2.4335, -0.3532, -0.4707, 0.4049, -0.4712]}
goal: {end_effector: {a3: [-0.2479, -0.41568], b3: [0.16904, 0.24949]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.4999, -0.3125], size: [0.0525, 0.0966], angle: 1.5813}
  - box: {center: [-0.4227, -0.371], size: [0.0404, 0.0274], angle: 1.636}
  - box: {center: [-0.3834, -0.4158], size: [0.0286, 0.0267], angle: 1.9623}
task:
  generator: ffplanner tasks
  seed: 0
  index: 13
  witness: task_013.witness.json
  duration_s: 6.45
  via_q: [-1.4139, 1.6271, -0.0133, 0.4076]
  end_q: [-3.094663, 1.0038, 0.7015, 0.4621, 2.1797]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
