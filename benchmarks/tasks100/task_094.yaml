# Random task 94 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_094.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.05 s with torques at
# most 50 % of the limits, replayed open-loop as 121 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0250 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.76, 2.2705, -2.0444]}
goal: {end_effector: [0.35195, 0.07213], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4257, 0.107], size: [0.0382, 0.025], angle: 2.7933}
task:
  generator: ffplanner tasks
  seed: 0
  index: 94
  witness: task_094.witness.json
  duration_s: 6.05
  via_q: [0.1802, 0.9193]
  end_q: [1.13511, -1.8698, 1.314]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
