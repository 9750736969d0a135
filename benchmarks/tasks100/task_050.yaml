# Random task 50 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_050.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.65 s with torques at
# most 50 % of the limits, replayed open-loop as 93 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0264 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.0843, 0.0384, -1.7127]}
goal: {end_effector: [0.24531, -0.31707], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.0416, -0.4685], size: [0.0568, 0.0245], angle: 1.5068}
task:
  generator: ffplanner tasks
  seed: 0
  index: 50
  witness: task_050.witness.json
  duration_s: 4.65
  via_q: [0.892, -1.1157]
  end_q: [-1.584156, 0.271, 1.1525]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
