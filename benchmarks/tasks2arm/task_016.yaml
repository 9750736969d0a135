# Random task 16 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_016.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 9.6 s with torques at
# most 50 % of the limits, replayed open-loop as 192 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0286 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [-2.3406, -0.1586, 0.7871, -0.4223, -1.4577]}
goal: {end_effector: {a3: [-0.39074, -0.12108], b3: [0.37188, 0.24252]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.4175, -0.4007], size: [0.0471, 0.0229], angle: 2.2379}
task:
  generator: ffplanner tasks
  seed: 0
  index: 16
  witness: task_016.witness.json
  duration_s: 9.6
  via_q: [1.22, -1.6914, -0.9684, 0.5319]
  end_q: [-2.165229, -1.9279, 1.5928, 0.3336, -1.5556]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
