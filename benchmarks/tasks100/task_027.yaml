# Random task 27 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_027.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.7 s with torques at
# most 50 % of the limits, replayed open-loop as 134 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0390 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.7008, 0.1649, 0.3692]}
goal: {end_effector: [0.10755, -0.13593], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.1381, -0.4068], size: [0.0506, 0.0503], angle: 2.0944}
  - box: {center: [-0.1606, -0.2551], size: [0.0537, 0.0268], angle: 1.7146}
task:
  generator: ffplanner tasks
  seed: 0
  index: 27
  witness: task_027.witness.json
  duration_s: 6.7
  via_q: [-1.791, 1.3403]
  end_q: [-1.968915, 0.4521, 2.3421]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
