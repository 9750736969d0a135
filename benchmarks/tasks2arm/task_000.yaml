# Random task 0 of `ffplanner tasks --seed 0` (uarm-e-2arm), solvable by construction.
# Witness (task_000.witness.json): a smooth rest-to-rest motion -- a minimum-jerk joint path bent
# through a via point, the base reacting with zero angular momentum -- of 8.7 s with torques at
# most 50 % of the limits, replayed open-loop as 174 piecewise-constant controls of 0.05 s (RK4,
# dt = 0.005 s), the last 6 corrected to end at rest. The goal: where that replay ends, reached at
# rest (every rate <= 0.01 rad/s). Obstacles: 3 boxes, each at least 0.02 m from every body along
# the witness (clearance 0.0266 m, checked every 0.001 s; DOP853 re-simulation passed); 3 of them
# block the straight joint-space path (the joints linearly from their start to their end angles,
# the base reacting).
model: uarm-e-2arm
start: {q: [3.0212, 0.8813, 0.7147, 0.8951, -0.5276]}
goal: {end_effector: {a3: [-0.46247, -0.08571], b3: [0.42411, 0.31849]}, tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [-0.5132, -0.2477], size: [0.0502, 0.0888], angle: 0.9716}
  - box: {center: [-0.4252, -0.2788], size: [0.0382, 0.0294], angle: 0.3088}
  - box: {center: [-0.4666, -0.1826], size: [0.0249, 0.0345], angle: 2.7069}
task:
  generator: ffplanner tasks
  seed: 0
  index: 0
  witness: task_000.witness.json
  duration_s: 8.7
  via_q: [-0.0673, 1.8501, 2.0617, -0.6755]
  end_q: [4.117513, -1.7333, 1.0521, 0.1204, -0.9014]
  margin_m: 0.02
  straight_path_blocked: true
  blocking_obstacles: [0, 1, 2]
