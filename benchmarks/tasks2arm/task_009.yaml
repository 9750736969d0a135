# Random task 9 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_009.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 11.05 s with torques at
# most 50 % of the limits, replayed open-loop as 221 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0257 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [3.0478, -1.2581, 0.8046, 2.0109, -1.6219]}
goal: {end_effector: {a3: [-0.46534, 0.27312], b3: [0.38439, 0.20911]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.406, 0.2579], size: [0.0325, 0.0323], angle: 1.0237}
task:
  generator: ffplanner tasks
  seed: 0
  index: 9
  witness: task_009.witness.json
  duration_s: 11.05
  via_q: [2.3131, -1.8949, 0.7772, 1.6381]
  end_q: [3.09472, -0.4839, -0.5782, 0.2726, 1.4111]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
