# Random task 80 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_080.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.75 s with torques at
# most 50 % of the limits, replayed open-loop as 115 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0268 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [0.2695, 0.2622, -0.4928]}
goal: {end_effector: [0.22321, -0.14824], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4341, 0.0142], size: [0.0277, 0.0505], angle: 0.7086}
task:
  generator: ffplanner tasks
  seed: 0
  index: 80
  witness: task_080.witness.json
  duration_s: 5.75
  via_q: [0.6431, -1.8233]
  end_q: [1.542137, -1.8117, -1.1211]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
