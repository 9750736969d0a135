# Random task 20 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_020.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 10.25 s with torques at
# most 50 % of the limits, replayed open-loop as 205 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0269 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.5832, -1.6846, 2.21]}
goal: {end_effector: [-0.0582, -0.17863], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.0944, -0.3032], size: [0.0674, 0.0433], angle: 2.9374}
  - box: {center: [-0.0398, -0.3554], size: [0.0231, 0.0474], angle: 1.826}
  - box: {center: [-0.0156, -0.4152], size: [0.069, 0.0751], angle: 1.9014}
task:
  generator: ffplanner tasks
  seed: 0
  index: 20
  witness: task_020.witness.json
  duration_s: 10.25
  via_q: [1.8322, 1.41]
  end_q: [-0.127455, -1.2219, -1.8959]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
