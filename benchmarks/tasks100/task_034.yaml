# Random task 34 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_034.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.05 s with torques at
# most 50 % of the limits, replayed open-loop as 101 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0264 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [3.0371, 0.5134, 0.5176]}
goal: {end_effector: [-0.35833, 0.09796], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.4506, 0.0068], size: [0.0204, 0.0202], angle: 2.6064}
  - box: {center: [-0.1377, -0.4631], size: [0.1116, 0.0285], angle: 0.3083}
task:
  generator: ffplanner tasks
  seed: 0
  index: 34
  witness: task_034.witness.json
  duration_s: 5.05
  via_q: [0.0839, -1.8346]
  end_q: [4.267353, -1.2987, -0.7131]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
