# Random task 61 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_061.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.8 s with torques at
# most 50 % of the limits, replayed open-loop as 156 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0277 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.8552, -0.4073, 1.9102]}
goal: {end_effector: [0.21463, -0.25156], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3298, -0.244], size: [0.0743, 0.0472], angle: 0.2199}
  - box: {center: [-0.0232, 0.3607], size: [0.0439, 0.0397], angle: 2.0301}
  - box: {center: [0.3214, -0.2967], size: [0.0253, 0.0202], angle: 1.9015}
task:
  generator: ffplanner tasks
  seed: 0
  index: 61
  witness: task_061.witness.json
  duration_s: 7.8
  via_q: [-1.6418, 1.2621]
  end_q: [-1.882516, 2.0703, -1.4686]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 2]
