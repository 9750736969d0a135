# Random task 64 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_064.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.35 s with torques at
# most 50 % of the limits, replayed open-loop as 147 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0263 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.8392, -0.3119, -2.2768]}
goal: {end_effector: [-0.01924, 0.25189], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.0726, 0.4073], size: [0.0398, 0.0435], angle: 0.9934}
  - box: {center: [0.1489, 0.4264], size: [0.0334, 0.0248], angle: 2.1711}
task:
  generator: ffplanner tasks
  seed: 0
  index: 64
  witness: task_064.witness.json
  duration_s: 7.35
  via_q: [-2.0543, 1.3043]
  end_q: [2.297808, -2.1158, 2.1686]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
