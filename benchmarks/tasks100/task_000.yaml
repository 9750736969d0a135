# Random task 0 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_000.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 3.95 s with torques at
# most 50 % of the limits, replayed open-loop as 79 piecewise-constant controls of 0.05 s (RK4, dt
# = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0295 m, checked every 0.001 s; DOP853 re-simulation passed); 1 of them
# blocks the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-1.0668, -0.3307, 0.1955]}
goal: {end_effector: [0.23858, -0.37275], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.2235, -0.4305], size: [0.021, 0.0245], angle: 0.1827}
  - box: {center: [-0.5027, -0.1924], size: [0.0977, 0.0571], angle: 0.1597}
  - box: {center: [0.3172, 0.385], size: [0.039, 0.0937], angle: 2.5793}
task:
  generator: ffplanner tasks
  seed: 0
  index: 0
  witness: task_000.witness.json
  duration_s: 3.95
  via_q: [1.412, -1.4664]
  end_q: [-1.938744, 1.1627, -0.0356]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0]
