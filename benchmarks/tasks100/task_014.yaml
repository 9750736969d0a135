# Random task 14 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_014.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.65 s with torques at
# most 50 % of the limits, replayed open-loop as 173 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0287 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.5285, 1.2477, 2.1053]}
goal: {end_effector: [0.21881, -0.33443], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4228, -0.2838], size: [0.039, 0.023], angle: 1.7996}
  - box: {center: [0.426, 0.0967], size: [0.0252, 0.1147], angle: 1.7553}
task:
  generator: ffplanner tasks
  seed: 0
  index: 14
  witness: task_014.witness.json
  duration_s: 8.65
  via_q: [-2.0476, -0.1986]
  end_q: [0.167179, -1.0733, -0.6537]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
