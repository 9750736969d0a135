# Random task 11 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_011.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 9.8 s with torques at
# most 50 % of the limits, replayed open-loop as 196 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0435 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [-2.4241, 1.2341, 0.8666, -1.1868, 1.2415]}
goal: {end_effector: {a3: [-0.4076, -0.27807], b3: [0.37381, 0.45736]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.0299, -0.4577], size: [0.0906, 0.0552], angle: 2.1912}
task:
  generator: ffplanner tasks
  seed: 0
  index: 11
  witness: task_011.witness.json
  duration_s: 9.8
  via_q: [1.7216, -1.566, -2.0927, 1.0778]
  end_q: [-2.69998, 0.9368, -1.5688, 0.5431, 0.0529]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
