# Random task 43 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_043.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 9.6 s with torques at
# most 50 % of the limits, replayed open-loop as 192 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0300 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.3569, -0.7579, -1.7644]}
goal: {end_effector: [0.36206, 0.10089], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3598, 0.0179], size: [0.0712, 0.0338], angle: 2.5907}
  - box: {center: [-0.4012, -0.3389], size: [0.0325, 0.1018], angle: 1.5465}
  - box: {center: [0.0574, -0.3429], size: [0.0726, 0.0862], angle: 2.0752}
task:
  generator: ffplanner tasks
  seed: 0
  index: 43
  witness: task_043.witness.json
  duration_s: 9.6
  via_q: [1.896, -0.1173]
  end_q: [1.867069, -1.8004, -0.104]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
