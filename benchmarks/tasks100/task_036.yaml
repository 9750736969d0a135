# Random task 36 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_036.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 9.45 s with torques at
# most 50 % of the limits, replayed open-loop as 189 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0279 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.4282, -1.2363, -1.6015]}
goal: {end_effector: [0.15559, 0.14802], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4016, 0.0103], size: [0.0245, 0.0353], angle: 1.8748}
  - box: {center: [-0.0817, -0.453], size: [0.0874, 0.0736], angle: 1.1911}
task:
  generator: ffplanner tasks
  seed: 0
  index: 36
  witness: task_036.witness.json
  duration_s: 9.45
  via_q: [1.822, 0.0404]
  end_q: [1.445038, -2.3474, 2.3508]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
