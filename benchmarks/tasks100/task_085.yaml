# Random task 85 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_085.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.75 s with torques at
# most 50 % of the limits, replayed open-loop as 135 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0294 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [2.4731, -0.6041, -0.5357]}
goal: {end_effector: [-0.02972, 0.23862], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.0291, 0.3229], size: [0.0412, 0.0388], angle: 1.6464}
task:
  generator: ffplanner tasks
  seed: 0
  index: 85
  witness: task_085.witness.json
  duration_s: 6.75
  via_q: [1.1189, 0.8327]
  end_q: [1.334723, 1.8269, -2.3514]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
