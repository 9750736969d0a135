# Random task 92 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_092.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.45 s with torques at
# most 50 % of the limits, replayed open-loop as 109 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0290 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.25, -1.9267, -0.6859]}
goal: {end_effector: [0.43895, 0.05052], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.485, -0.066], size: [0.1079, 0.0441], angle: 0.1502}
  - box: {center: [0.3851, -0.1907], size: [0.0314, 0.0447], angle: 1.5014}
task:
  generator: ffplanner tasks
  seed: 0
  index: 92
  witness: task_092.witness.json
  duration_s: 5.45
  via_q: [-1.4267, 1.3084]
  end_q: [-0.811809, 1.2298, -0.1896]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
