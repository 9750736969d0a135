# Random task 75 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_075.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 10.3 s with torques at
# most 50 % of the limits, replayed open-loop as 206 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0269 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.1205, 1.0502, 1.9628]}
goal: {end_effector: [0.12508, -0.21635], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.095, -0.2168], size: [0.0232, 0.0203], angle: 2.1753}
  - box: {center: [-0.0563, 0.4873], size: [0.0354, 0.107], angle: 0.0722}
task:
  generator: ffplanner tasks
  seed: 0
  index: 75
  witness: task_075.witness.json
  duration_s: 10.3
  via_q: [0.6467, -2.314]
  end_q: [-0.433952, -2.0888, 2.2014]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
