# Random task 38 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_038.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.9 s with torques at
# most 50 % of the limits, replayed open-loop as 118 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0286 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.1659, -0.0939, -1.4871]}
goal: {end_effector: [0.15727, 0.28331], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3467, 0.3156], size: [0.0679, 0.0262], angle: 2.0066}
  - box: {center: [0.3639, 0.2202], size: [0.0258, 0.0326], angle: 1.8518}
task:
  generator: ffplanner tasks
  seed: 0
  index: 38
  witness: task_038.witness.json
  duration_s: 5.9
  via_q: [0.9851, -0.8018]
  end_q: [1.725369, -1.8046, 1.7403]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
