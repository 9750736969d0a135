# Random task 65 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_065.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.7 s with torques at
# most 50 % of the limits, replayed open-loop as 94 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0294 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.465, -0.2552, 2.079]}
goal: {end_effector: [0.3342, -0.2117], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4513, -0.041], size: [0.025, 0.0289], angle: 1.9278}
  - box: {center: [-0.1566, 0.467], size: [0.03, 0.1052], angle: 2.1112}
  - box: {center: [0.3363, 0.4234], size: [0.0402, 0.104], angle: 1.1742}
task:
  generator: ffplanner tasks
  seed: 0
  index: 65
  witness: task_065.witness.json
  duration_s: 4.7
  via_q: [-0.5106, -0.113]
  end_q: [-0.738041, 0.9597, -1.4167]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
