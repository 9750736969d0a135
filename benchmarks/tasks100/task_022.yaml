# Random task 22 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_022.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.7 s with torques at
# most 50 % of the limits, replayed open-loop as 94 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0240 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.9039, -1.6008, -0.4679]}
goal: {end_effector: [0.17523, 0.3035], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3479, 0.307], size: [0.0799, 0.0259], angle: 1.203}
  - box: {center: [0.3028, 0.317], size: [0.034, 0.0307], angle: 1.3601}
  - box: {center: [0.3789, 0.2237], size: [0.0229, 0.0599], angle: 2.1385}
task:
  generator: ffplanner tasks
  seed: 0
  index: 22
  witness: task_022.witness.json
  duration_s: 4.7
  via_q: [0.1851, -1.5305]
  end_q: [-0.207663, 2.1126, -1.1082]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
