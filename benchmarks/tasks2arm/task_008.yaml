# Random task 8 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_008.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.4 s with torques at
# most 50 % of the limits, replayed open-loop as 148 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0969 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [-2.4827, 1.3931, -0.3224, -0.9998, -1.0429]}
goal: {end_effector: {a3: [-0.37164, -0.26072], b3: [0.35156, 0.32009]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.5203, 0.0829], size: [0.0383, 0.1013], angle: 2.1846}
task:
  generator: ffplanner tasks
  seed: 0
  index: 8
  witness: task_008.witness.json
  duration_s: 7.4
  via_q: [1.0778, -2.0568, 0.7852, -1.8681]
  end_q: [-2.276496, 0.5573, -1.7212, -1.0567, 1.5983]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
