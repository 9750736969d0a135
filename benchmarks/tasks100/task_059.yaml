# Random task 59 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_059.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.3 s with torques at
# most 50 % of the limits, replayed open-loop as 86 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0279 m, checked every 0.001 s; DOP853 re-simulation passed); 2 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.5501, 0.5309, 0.4332]}
goal: {end_effector: [-0.09611, -0.22792], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.0245, -0.4419], size: [0.046, 0.0218], angle: 0.6522}
  - box: {center: [-0.0453, -0.3591], size: [0.037, 0.0247], angle: 2.0983}
task:
  generator: ffplanner tasks
  seed: 0
  index: 59
  witness: task_059.witness.json
  duration_s: 4.3
  via_q: [0.3047, -1.6592]
  end_q: [-0.313139, -1.2098, -1.5887]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1]
