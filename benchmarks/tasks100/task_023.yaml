# Random task 23 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_023.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.6 s with torques at
# most 50 % of the limits, replayed open-loop as 152 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0293 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.0788, -2.0766, 0.7782]}
goal: {end_effector: [-0.22924, -0.097], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3551, -0.2043], size: [0.0368, 0.0353], angle: 2.5631}
  - box: {center: [-0.3271, -0.1264], size: [0.0496, 0.0439], angle: 1.1821}
task:
  generator: ffplanner tasks
  seed: 0
  index: 23
  witness: task_023.witness.json
  duration_s: 7.6
  via_q: [1.4724, -0.0334]
  end_q: [-2.075826, 0.1223, -2.1816]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
