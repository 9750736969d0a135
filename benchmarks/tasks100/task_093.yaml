# Random task 93 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_093.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.9 s with torques at
# most 50 % of the limits, replayed open-loop as 98 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0323 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.6156, 1.4986, 1.2085]}
goal: {end_effector: [0.45071, 0.14304], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.4054, 0.2557], size: [0.0599, 0.0528], angle: 3.0498}
task:
  generator: ffplanner tasks
  seed: 0
  index: 93
  witness: task_093.witness.json
  duration_s: 4.9
  via_q: [-0.7957, 1.8332]
  end_q: [0.801897, -0.7644, 0.2875]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
