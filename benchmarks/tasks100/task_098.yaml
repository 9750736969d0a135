# Random task 98 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_098.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.3 s with torques at
# most 50 % of the limits, replayed open-loop as 106 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0306 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.1807, 1.5095, -0.968]}
goal: {end_effector: [-0.12154, -0.34585], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.0063, -0.4858], size: [0.0413, 0.0646], angle: 0.463}
  - box: {center: [-0.0966, 0.4526], size: [0.078, 0.0771], angle: 2.6373}
task:
  generator: ffplanner tasks
  seed: 0
  index: 98
  witness: task_098.witness.json
  duration_s: 5.3
  via_q: [-0.2325, 1.469]
  end_q: [-0.213838, -1.9721, 0.0413]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
