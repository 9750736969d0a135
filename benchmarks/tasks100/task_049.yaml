# Random task 49 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_049.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.5 s with torques at
# most 50 % of the limits, replayed open-loop as 150 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0282 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [0.7225, -0.38, -1.8671]}
goal: {end_effector: [0.40702, 0.19355], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4054, 0.0051], size: [0.0224, 0.0392], angle: 2.6848}
  - box: {center: [0.406, 0.0895], size: [0.0337, 0.0272], angle: 0.6619}
  - box: {center: [0.3771, -0.0517], size: [0.0354, 0.0213], angle: 2.8369}
task:
  generator: ffplanner tasks
  seed: 0
  index: 49
  witness: task_049.witness.json
  duration_s: 7.5
  via_q: [1.9958, -1.1067]
  end_q: [0.530032, -0.5818, 0.9192]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
