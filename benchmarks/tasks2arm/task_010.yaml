# Random task 10 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_010.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.15 s with torques at
# most 50 % of the limits, replayed open-loop as 103 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0279 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [1.3768, -0.4661, 2.0414, 0.1697, -1.1285]}
goal: {end_effector: {a3: [0.13059, 0.51575], b3: [-0.0069, -0.49179]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.0065, 0.5321], size: [0.0321, 0.0288], angle: 2.1581}
task:
  generator: ffplanner tasks
  seed: 0
  index: 10
  witness: task_010.witness.json
  duration_s: 5.15
  via_q: [0.0049, -0.0223, 0.7804, 0.911]
  end_q: [0.394573, 1.2552, -0.2553, 1.7663, -0.5195]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
