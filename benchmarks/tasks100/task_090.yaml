# Random task 90 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_090.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.65 s with torques at
# most 50 % of the limits, replayed open-loop as 93 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0256 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [0.829, -1.7745, -0.7742]}
goal: {end_effector: [0.40562, 0.00084], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4747, -0.1562], size: [0.0216, 0.0452], angle: 1.0895}
task:
  generator: ffplanner tasks
  seed: 0
  index: 90
  witness: task_090.witness.json
  duration_s: 4.65
  via_q: [-0.5712, 1.1047]
  end_q: [-1.143275, 1.0942, 0.5783]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
