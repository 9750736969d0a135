# Random task 67 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_067.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.9 s with torques at
# most 50 % of the limits, replayed open-loop as 98 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0299 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.0738, 0.3236, -0.6256]}
goal: {end_effector: [-0.05342, 0.3412], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.053, 0.4164], size: [0.048, 0.031], angle: 2.3866}
  - box: {center: [0.1208, 0.42], size: [0.0428, 0.0416], angle: 2.1479}
  - box: {center: [0.4472, -0.1992], size: [0.0868, 0.0695], angle: 0.7036}
task:
  generator: ffplanner tasks
  seed: 0
  index: 67
  witness: task_067.witness.json
  duration_s: 4.9
  via_q: [1.5193, -2.2206]
  end_q: [-0.203415, 2.1771, -0.0123]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
