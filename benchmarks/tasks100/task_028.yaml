# Random task 28 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_028.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.6 s with torques at
# most 50 % of the limits, replayed open-loop as 132 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0287 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [3.0583, -1.647, 1.1157]}
goal: {end_effector: [-0.28823, 0.22311], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3496, 0.314], size: [0.045, 0.0656], angle: 3.1344}
  - box: {center: [0.3587, 0.133], size: [0.0621, 0.0957], angle: 1.2499}
task:
  generator: ffplanner tasks
  seed: 0
  index: 28
  witness: task_028.witness.json
  duration_s: 6.6
  via_q: [1.5938, -1.1508]
  end_q: [1.102803, 2.078, -0.8219]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
