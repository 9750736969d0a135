# Random task 71 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_071.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 3.65 s with torques at
# most 50 % of the limits, replayed open-loop as 73 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0277 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [2.6652, 1.6839, 1.7265]}
goal: {end_effector: [-0.28815, -0.38423], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.231, -0.1213], size: [0.0208, 0.0246], angle: 2.6841}
task:
  generator: ffplanner tasks
  seed: 0
  index: 71
  witness: task_071.witness.json
  duration_s: 3.65
  via_q: [1.4852, 0.2943]
  end_q: [3.764361, 0.2065, 0.3435]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
