# Random task 82 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_082.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 4.65 s with torques at
# most 50 % of the limits, replayed open-loop as 93 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 2 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0283 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [2.1756, 1.6345, -0.7342]}
goal: {end_effector: [-0.40237, 0.09317], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.4805, 0.008], size: [0.021, 0.0305], angle: 0.5603}
  - box: {center: [0.3859, 0.2859], size: [0.0331, 0.1018], angle: 1.0119}
task:
  generator: ffplanner tasks
  seed: 0
  index: 82
  witness: task_082.witness.json
  duration_s: 4.65
  via_q: [-0.4005, -0.7253]
  end_q: [3.864481, -1.5636, 0.7571]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
