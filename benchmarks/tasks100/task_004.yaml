# Random task 4 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_004.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.2 s with torques at
# most 50 % of the limits, replayed open-loop as 144 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0286 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [2.86, -1.037, 2.0221]}
goal: {end_effector: [-0.10923, 0.16543], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3568, 0.2927], size: [0.0953, 0.0267], angle: 2.5066}
  - box: {center: [-0.2775, 0.3296], size: [0.0548, 0.027], angle: 1.3797}
task:
  generator: ffplanner tasks
  seed: 0
  index: 4
  witness: task_004.witness.json
  duration_s: 7.2
  via_q: [-2.2998, -0.4451]
  end_q: [3.190282, -0.3953, -2.242]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
