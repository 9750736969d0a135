# Random task 6 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_006.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.85 s with torques at
# most 50 % of the limits, replayed open-loop as 157 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0384 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [3.0352, -2.1312, 2.2167, 1.5155, -0.6084]}
goal: {end_effector: {a3: [-0.3503, -0.16823], b3: [0.33317, -0.31789]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.5245, 0.0792], size: [0.0654, 0.0714], angle: 0.0552}
  - box: {center: [-0.5767, -0.0728], size: [0.0614, 0.068], angle: 3.1031}
task:
  generator: ffplanner tasks
  seed: 0
  index: 6
  witness: task_006.witness.json
  duration_s: 7.85
  via_q: [0.4467, 1.3917, 1.651, -0.7908]
  end_q: [3.026383, 1.7607, -1.4798, -1.2911, 0.6121]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
