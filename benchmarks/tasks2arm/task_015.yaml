# Random task 15 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_015.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.9 s with torques at
# most 50 % of the limits, replayed open-loop as 138 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0337 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [0.4547, -0.3244, -0.3622, -1.2147, 1.3417]}
goal: {end_effector: {a3: [-0.08895, -0.12532], b3: [-0.0103, -0.27125]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.4996, -0.1857], size: [0.031, 0.0298], angle: 2.2936}
  - box: {center: [-0.368, 0.4959], size: [0.1025, 0.0515], angle: 2.9005}
  - box: {center: [-0.3475, -0.553], size: [0.0519, 0.0832], angle: 2.8685}
task:
  generator: ffplanner tasks
  seed: 0
  index: 15
  witness: task_015.witness.json
  duration_s: 6.9
  via_q: [-1.8008, -0.0466, 0.6172, -1.2991]
  end_q: [-0.020281, -1.7383, -1.5233, 1.3636, 1.1833]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
