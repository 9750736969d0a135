# Random task 83 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_083.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.6 s with torques at
# most 50 % of the limits, replayed open-loop as 112 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0305 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [2.9439, -0.2894, 1.6516]}
goal: {end_effector: [-0.2551, 0.1476], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.4738, 0.1383], size: [0.0555, 0.0329], angle: 1.9032}
task:
  generator: ffplanner tasks
  seed: 0
  index: 83
  witness: task_083.witness.json
  duration_s: 5.6
  via_q: [0.7642, 0.6253]
  end_q: [2.792054, 0.821, -2.0887]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
