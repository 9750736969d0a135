# Random task 40 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_040.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.55 s with torques at
# most 50 % of the limits, replayed open-loop as 131 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0289 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [0.5689, -2.137, -0.7279]}
goal: {end_effector: [0.19041, -0.02549], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.0807, -0.4054], size: [0.051, 0.0266], angle: 2.3109}
task:
  generator: ffplanner tasks
  seed: 0
  index: 40
  witness: task_040.witness.json
  duration_s: 6.55
  via_q: [0.8216, -0.945]
  end_q: [-1.66674, 0.9896, 1.9914]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
