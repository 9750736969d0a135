# Random task 5 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_005.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.35 s with torques at
# most 50 % of the limits, replayed open-loop as 107 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0253 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.5923, 1.3251, 1.3898]}
goal: {end_effector: [-0.38435, 0.07577], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3356, -0.0182], size: [0.0213, 0.0211], angle: 1.6842}
  - box: {center: [-0.3116, -0.2148], size: [0.1177, 0.0212], angle: 0.5081}
  - box: {center: [-0.1188, 0.3429], size: [0.074, 0.0673], angle: 1.697}
task:
  generator: ffplanner tasks
  seed: 0
  index: 5
  witness: task_005.witness.json
  duration_s: 5.35
  via_q: [-0.4479, 1.7795]
  end_q: [1.515947, 1.6058, 0.1593]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
