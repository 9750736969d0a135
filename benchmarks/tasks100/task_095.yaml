# Random task 95 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_095.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.8 s with torques at
# most 50 % of the limits, replayed open-loop as 156 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0262 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.9636, -0.1833, 0.4849]}
goal: {end_effector: [-0.11053, -0.24176], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3455, -0.1504], size: [0.0277, 0.0383], angle: 3.037}
  - box: {center: [-0.3852, -0.2033], size: [0.0848, 0.0496], angle: 2.3944}
  - box: {center: [-0.2339, 0.4457], size: [0.1021, 0.0601], angle: 2.878}
task:
  generator: ffplanner tasks
  seed: 0
  index: 95
  witness: task_095.witness.json
  duration_s: 7.8
  via_q: [-1.7161, 2.0701]
  end_q: [-4.279754, 1.9694, 1.0453]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
