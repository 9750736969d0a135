# Random task 13 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_013.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.5 s with torques at
# most 50 % of the limits, replayed open-loop as 90 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0249 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.5549, -0.8281, -1.2317]}
goal: {end_effector: [-0.06933, -0.26072], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.1979, -0.3456], size: [0.0232, 0.0204], angle: 1.2554}
  - box: {center: [-0.2821, -0.3385], size: [0.0664, 0.0297], angle: 0.921}
  - box: {center: [-0.307, -0.2948], size: [0.02, 0.0201], angle: 0.8117}
task:
  generator: ffplanner tasks
  seed: 0
  index: 13
  witness: task_013.witness.json
  duration_s: 4.5
  via_q: [-1.8477, 0.5073]
  end_q: [-1.981842, -0.927, 2.2361]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
