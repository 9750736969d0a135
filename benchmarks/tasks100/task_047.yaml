# Random task 47 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_047.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 7.6 s with torques at
# most 50 % of the limits, replayed open-loop as 152 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 1 box, each at least 0.02 m from every body along
# the witness (clearance 0.0268 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-0.7619, 0.6733, 2.2008]}
goal: {end_effector: [0.38837, 0.08363], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.3538, 0.1628], size: [0.043, 0.0213], angle: 0.9343}
task:
  generator: ffplanner tasks
  seed: 0
  index: 47
  witness: task_047.witness.json
  duration_s: 7.6
  via_q: [0.8384, -1.4075]
  end_q: [-1.176904, 1.6628, -0.0392]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
