# Random task 29 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_029.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 5.8 s with torques at
# most 50 % of the limits, replayed open-loop as 116 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0247 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.1171, -1.5166, 1.3225]}
goal: {end_effector: [0.19509, -0.38991], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3993, -0.0548], size: [0.1001, 0.0583], angle: 1.6787}
  - box: {center: [0.222, 0.2084], size: [0.0753, 0.085], angle: 0.5097}
  - box: {center: [0.3049, -0.3425], size: [0.0201, 0.0219], angle: 1.1942}
task:
  generator: ffplanner tasks
  seed: 0
  index: 29
  witness: task_029.witness.json
  duration_s: 5.8
  via_q: [-2.2635, 2.0372]
  end_q: [-0.415483, -0.4828, -0.7503]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [2]
