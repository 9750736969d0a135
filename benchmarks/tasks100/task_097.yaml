# Random task 97 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_097.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.3 s with torques at
# most 50 % of the limits, replayed open-loop as 86 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0298 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.0439, -0.3105, 0.7828]}
goal: {end_effector: [0.0329, -0.32361], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.0988, -0.433], size: [0.0436, 0.0313], angle: 1.9481}
  - box: {center: [0.297, -0.4089], size: [0.0481, 0.0835], angle: 2.9365}
  - box: {center: [-0.2751, 0.4578], size: [0.0511, 0.0993], angle: 2.6928}
task:
  generator: ffplanner tasks
  seed: 0
  index: 97
  witness: task_097.witness.json
  duration_s: 4.3
  via_q: [1.7299, -0.6836]
  end_q: [-3.482019, 1.9903, 0.5139]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
