# Random task 48 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_048.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.85 s with torques at
# most 50 % of the limits, replayed open-loop as 117 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0352 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.1929, -1.542, -1.425]}
goal: {end_effector: [-0.25206, -0.15939], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.5006, 0.0597], size: [0.0495, 0.0596], angle: 2.3746}
task:
  generator: ffplanner tasks
  seed: 0
  index: 48
  witness: task_048.witness.json
  duration_s: 5.85
  via_q: [0.7165, -1.5969]
  end_q: [-4.193887, 1.2976, 1.2411]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
