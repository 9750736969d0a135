# Random task 77 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_077.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.85 s with torques at
# most 50 % of the limits, replayed open-loop as 97 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0278 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.9262, -0.7979, 0.3001]}
goal: {end_effector: [-0.35502, -0.10162], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.4839, 0.0657], size: [0.0435, 0.0549], angle: 1.8324}
  - box: {center: [0.1914, 0.4357], size: [0.0977, 0.0463], angle: 2.591}
task:
  generator: ffplanner tasks
  seed: 0
  index: 77
  witness: task_077.witness.json
  duration_s: 4.85
  via_q: [1.1174, -1.5195]
  end_q: [-4.33067, 1.4153, 0.6304]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
