# Two arms on one base (models/uarm_e_2arm.yaml): both end-effectors from above the base
# to points below it, around a box beside arm a's path; arrive at rest (every joint and
# base rate at most 0.01 rad/s at the end).
model: uarm-e-2arm
start: {q: [0.0, 1.2, 0.6, -1.2, -0.6]}
goal:
  end_effector: {a3: [0.40, -0.10], b3: [-0.36, -0.16]}
  tolerance: 0.01
  max_rate: 0.01
obstacles:
  - box: {center: [0.43, 0.16], size: [0.07, 0.05], angle: 0.0}
