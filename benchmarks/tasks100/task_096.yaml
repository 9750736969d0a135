# Random task 96 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_096.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.5 s with torques at
# most 50 % of the limits, replayed open-loop as 110 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0286 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [0.0724, 0.5241, -0.022]}
goal: {end_effector: [0.15113, -0.08378], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.4734, -0.0968], size: [0.0853, 0.0636], angle: 1.3229}
  - box: {center: [0.232, 0.1756], size: [0.0259, 0.0317], angle: 2.4125}
task:
  generator: ffplanner tasks
  seed: 0
  index: 96
  witness: task_096.witness.json
  duration_s: 5.5
  via_q: [-1.9393, 0.4527]
  end_q: [1.678435, -1.5989, -1.7948]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [1]
