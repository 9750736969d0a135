# Random task 62 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_062.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.6 s with torques at
# most 50 % of the limits, replayed open-loop as 132 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0300 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.5478, -0.4387, -1.5235]}
goal: {end_effector: [-0.39232, 0.00095], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.4522, 0.0328], size: [0.0201, 0.0229], angle: 0.289}
  - box: {center: [-0.0637, 0.2408], size: [0.0595, 0.1007], angle: 0.8222}
task:
  generator: ffplanner tasks
  seed: 0
  index: 62
  witness: task_062.witness.json
  duration_s: 6.6
  via_q: [-1.0688, -2.1104]
  end_q: [-2.281415, -1.6452, 1.0812]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
