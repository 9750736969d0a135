# Random task 52 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_052.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 3.95 s with torques at
# most 50 % of the limits, replayed open-loop as 79 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0288 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.3687, 2.2893, 0.6085]}
goal: {end_effector: [0.33131, -0.23465], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.2989, -0.0687], size: [0.0382, 0.0482], angle: 1.6389}
  - box: {center: [0.3637, -0.128], size: [0.0357, 0.0711], angle: 2.6067}
task:
  generator: ffplanner tasks
  seed: 0
  index: 52
  witness: task_052.witness.json
  duration_s: 3.95
  via_q: [0.7945, 2.2161]
  end_q: [-1.375941, 0.4325, 1.0351]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
