# Random task 81 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_081.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.85 s with torques at
# most 50 % of the limits, replayed open-loop as 157 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0277 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [0.8721, 0.0621, 1.6835]}
goal: {end_effector: [0.30528, 0.29279], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.1856, 0.4422], size: [0.0524, 0.073], angle: 0.1516}
  - box: {center: [0.1852, 0.3688], size: [0.0245, 0.0268], angle: 2.8802}
task:
  generator: ffplanner tasks
  seed: 0
  index: 81
  witness: task_081.witness.json
  duration_s: 7.85
  via_q: [1.988, -2.0005]
  end_q: [1.838029, -1.1186, -0.3613]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
