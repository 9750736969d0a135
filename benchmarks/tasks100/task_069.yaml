# Random task 69 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_069.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.35 s with torques at
# most 50 % of the limits, replayed open-loop as 167 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0287 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.8795, -1.9623, -0.089]}
goal: {end_effector: [-0.01436, -0.26434], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.2013, -0.3663], size: [0.059, 0.0409], angle: 1.3897}
  - box: {center: [-0.2702, -0.3364], size: [0.0264, 0.0219], angle: 0.2306}
task:
  generator: ffplanner tasks
  seed: 0
  index: 69
  witness: task_069.witness.json
  duration_s: 8.35
  via_q: [1.9243, -1.5882]
  end_q: [-2.334887, -0.0335, 2.0722]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
