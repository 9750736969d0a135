# Random task 55 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_055.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.85 s with torques at
# most 50 % of the limits, replayed open-loop as 97 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0296 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.9279, 1.2049, 0.4591]}
goal: {end_effector: [-0.16363, -0.05517], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.2744, -0.4096], size: [0.0386, 0.0283], angle: 2.6534}
  - box: {center: [-0.2573, 0.0229], size: [0.0815, 0.0688], angle: 1.3331}
task:
  generator: ffplanner tasks
  seed: 0
  index: 55
  witness: task_055.witness.json
  duration_s: 4.85
  via_q: [1.2527, -0.6003]
  end_q: [-1.510855, -0.7342, -2.2144]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
