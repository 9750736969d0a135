# Random task 53 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_053.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.6 s with torques at
# most 50 % of the limits, replayed open-loop as 152 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0301 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.828, 1.9406, 0.7965]}
goal: {end_effector: [0.33525, -0.32289], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3818, -0.1747], size: [0.0321, 0.0355], angle: 0.898}
task:
  generator: ffplanner tasks
  seed: 0
  index: 53
  witness: task_053.witness.json
  duration_s: 7.6
  via_q: [-1.6418, 2.0912]
  end_q: [-0.450997, -0.0696, -0.6437]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
