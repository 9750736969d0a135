# Random task 26 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_026.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.7 s with torques at
# most 50 % of the limits, replayed open-loop as 114 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0299 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.2042, -1.6351, 0.0075]}
goal: {end_effector: [-0.10234, 0.10512], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3013, 0.2026], size: [0.0215, 0.0304], angle: 1.0304}
task:
  generator: ffplanner tasks
  seed: 0
  index: 26
  witness: task_026.witness.json
  duration_s: 5.7
  via_q: [0.702, -1.6733]
  end_q: [-2.582883, -0.8131, -2.3066]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
