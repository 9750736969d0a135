# The paper's Section 5 task (DESIGN.md fixes it): UARM-E with two active joints,
# one rectangular obstacle, goal region of 0.01 m around the end-effector goal.
model: ../uarm_e.yaml
start: {q: [0.0, 1.2, 0.6]}
goal: {end_effector: [0.3766, 0.1142], tolerance: 0.01}
obstacles:
  - box: {center: [0.235, 0.367], size: [0.087, 0.052], angle: 0.0}
