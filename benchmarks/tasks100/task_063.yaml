# Random task 63 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_063.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.85 s with torques at
# most 50 % of the limits, replayed open-loop as 137 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0319 m, checked every 0.001 s; DOP853 re-simulation passed); 0 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [2.6163, -1.8881, 1.292]}
goal: {end_effector: [-0.22912, 0.26382], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.2523, 0.0098], size: [0.0541, 0.0275], angle: 2.8688}
task:
  generator: ffplanner tasks
  seed: 0
  index: 63
  witness: task_063.witness.json
  duration_s: 6.85
  via_q: [1.4554, 0.5004]
  end_q: [0.490279, 1.851, 0.3929]
  margin_m: 0.02
  straight_path_blocked: false
  blocking_obstacles: []
