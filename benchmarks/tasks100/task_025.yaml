# Random task 25 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_025.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7 s with torques at most
# 50 % of the limits, replayed open-loop as 140 piecewise-constant controls of 0.05 s (RK4, dt =
# 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at rest
# (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along the
# witness (clearance 0.1079 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.9922, 1.8343, -2.3531]}
goal: {end_effector: [0.30703, -0.03898], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4623, -0.1584], size: [0.0738, 0.0901], angle: 1.7652}
task:
  generator: ffplanner tasks
  seed: 0
  index: 25
  witness: task_025.witness.json
  duration_s: 7.0
  via_q: [1.7522, 0.4285]
  end_q: [0.345207, -1.6673, 1.9187]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
