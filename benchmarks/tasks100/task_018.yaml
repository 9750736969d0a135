# Random task 18 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_018.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.75 s with torques at
# most 50 % of the limits, replayed open-loop as 155 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0315 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.5261, -1.4077, 1.3208]}
goal: {end_effector: [-0.26813, 0.21819], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3655, 0.1825], size: [0.0285, 0.0527], angle: 0.8603}
task:
  generator: ffplanner tasks
  seed: 0
  index: 18
  witness: task_018.witness.json
  duration_s: 7.75
  via_q: [1.0169, -2.2694]
  end_q: [-1.956032, -1.9579, -0.3132]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
