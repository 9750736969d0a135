# Random task 46 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_046.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.15 s with torques at
# most 50 % of the limits, replayed open-loop as 163 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0306 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [0.1526, -2.257, -0.3042]}
goal: {end_effector: [0.17961, -0.13939], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.0377, 0.4955], size: [0.0738, 0.0866], angle: 0.9179}
  - box: {center: [-0.296, -0.2351], size: [0.109, 0.0387], angle: 2.051}
  - box: {center: [0.2097, -0.3993], size: [0.0264, 0.0334], angle: 0.7726}
task:
  generator: ffplanner tasks
  seed: 0
  index: 46
  witness: task_046.witness.json
  duration_s: 8.15
  via_q: [1.679, -0.806]
  end_q: [-2.252538, 1.0972, 1.756]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [2]
