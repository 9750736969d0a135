# Random task 89 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_089.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.35 s with torques at
# most 50 % of the limits, replayed open-loop as 87 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0264 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [1.327, 1.9303, 1.3129]}
goal: {end_effector: [-0.31836, 0.25565], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.254, -0.0634], size: [0.0346, 0.0228], angle: 0.9595}
  - box: {center: [-0.4028, 0.148], size: [0.0434, 0.0294], angle: 2.0819}
  - box: {center: [-0.3676, 0.009], size: [0.0241, 0.111], angle: 2.0202}
task:
  generator: ffplanner tasks
  seed: 0
  index: 89
  witness: task_089.witness.json
  duration_s: 4.35
  via_q: [0.2012, 2.2666]
  end_q: [3.284986, -1.5222, 0.9568]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
