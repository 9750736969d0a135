# Random task 12 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_012.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.8 s with torques at
# most 50 % of the limits, replayed open-loop as 136 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0259 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.126, 1.5316, -1.193]}
goal: {end_effector: [0.10893, 0.34091], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.0637, 0.4181], size: [0.0208, 0.0418], angle: 2.617}
  - box: {center: [-0.0071, 0.4435], size: [0.0241, 0.0413], angle: 2.3424}
  - box: {center: [0.4202, 0.183], size: [0.0911, 0.0647], angle: 2.6826}
task:
  generator: ffplanner tasks
  seed: 0
  index: 12
  witness: task_012.witness.json
  duration_s: 6.8
  via_q: [1.4777, -2.0069]
  end_q: [3.002289, -1.8465, -0.2958]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
