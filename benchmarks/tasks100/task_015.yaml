# Random task 15 of `ffplanner tasks --seed 0` (uarm-e), solvable by construction.
# Witness (task_015.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 6.35 s with torques at
# most 50 % of the limits, replayed open-loop as 127 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0284 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e
start: {q: [-2.7256, 1.5489, 1.021]}
goal: {end_effector: [-0.18435, -0.32162], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.0308, -0.4482], size: [0.0445, 0.0253], angle: 3.0079}
  - box: {center: [-0.0333, -0.4444], size: [0.0382, 0.0205], angle: 0.671}
  - box: {center: [-0.0992, -0.4554], size: [0.0558, 0.0508], angle: 3.0555}
task:
  generator: ffplanner tasks
  seed: 0
  index: 15
  witness: task_015.witness.json
  duration_s: 6.35
  via_q: [1.2146, -1.438]
  end_q: [-0.438231, -1.9034, -0.0133]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
