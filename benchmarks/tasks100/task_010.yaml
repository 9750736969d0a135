# Random task 10 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_010.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.25 s with torques at
# most 50 % of the limits, replayed open-loop as 85 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0250 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.8385, -1.4276, -1.3931]}
goal: {end_effector: [-0.39546, -0.0921], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.2218, -0.1722], size: [0.02, 0.02], angle: 1.1755}
task:
  generator: ffplanner tasks
  seed: 0
  index: 10
  witness: task_010.witness.json
  duration_s: 4.25
  via_q: [-0.3844, 0.1756]
  end_q: [-3.572026, 1.4156, -1.1134]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
