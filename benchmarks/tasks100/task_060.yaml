# Random task 60 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_060.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.45 s with torques at
# most 50 % of the limits, replayed open-loop as 149 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0268 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.2462, 2.1574, -2.1565]}
goal: {end_effector: [0.17161, -0.13446], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.2183, -0.1953], size: [0.0242, 0.0239], angle: 0.7198}
  - box: {center: [-0.2198, 0.3154], size: [0.0556, 0.0385], angle: 2.6335}
  - box: {center: [-0.2441, 0.2523], size: [0.0252, 0.0338], angle: 3.023}
task:
  generator: ffplanner tasks
  seed: 0
  index: 60
  witness: task_060.witness.json
  duration_s: 7.45
  via_q: [-0.3489, 1.5011]
  end_q: [-1.83955, 0.5807, 2.0605]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
