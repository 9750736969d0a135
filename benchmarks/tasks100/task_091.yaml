# Random task 91 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_091.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.1 s with torques at
# most 50 % of the limits, replayed open-loop as 142 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0260 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [2.1368, 1.3641, 1.2932]}
goal: {end_effector: [-0.35196, -0.09347], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.3592, -0.155], size: [0.0201, 0.02], angle: 2.5689}
  - box: {center: [-0.306, -0.1988], size: [0.0231, 0.0263], angle: 1.5344}
  - box: {center: [0.2576, 0.2705], size: [0.0384, 0.0995], angle: 1.2286}
task:
  generator: ffplanner tasks
  seed: 0
  index: 91
  witness: task_091.witness.json
  duration_s: 7.1
  via_q: [-0.8216, 1.4165]
  end_q: [1.874428, 2.1132, -0.6164]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
