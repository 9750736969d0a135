# Random task 32 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_032.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.8 s with torques at
# most 50 % of the limits, replayed open-loop as 156 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0328 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [2.2204, 2.1928, 0.0459]}
goal: {end_effector: [-0.44396, -0.15471], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3725, -0.2343], size: [0.0377, 0.0277], angle: 1.7198}
  - box: {center: [-0.4503, -0.2357], size: [0.0597, 0.039], angle: 1.2649}
task:
  generator: ffplanner tasks
  seed: 0
  index: 32
  witness: task_032.witness.json
  duration_s: 7.8
  via_q: [-1.573, 1.7017]
  end_q: [4.033762, -0.8187, 0.2453]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
