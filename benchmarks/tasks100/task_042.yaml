# Random task 42 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_042.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 3.3 s with torques at
# most 50 % of the limits, replayed open-loop as 66 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0312 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [0.7939, -1.6921, 1.2504]}
goal: {end_effector: [0.42149, -0.12587], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4577, -0.0646], size: [0.0208, 0.0472], angle: 1.1599}
task:
  generator: ffplanner tasks
  seed: 0
  index: 42
  witness: task_042.witness.json
  duration_s: 3.3
  via_q: [-1.4285, -0.3529]
  end_q: [0.5231, -0.736, -0.5285]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
