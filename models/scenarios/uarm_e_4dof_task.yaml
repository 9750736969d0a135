# The paper's Section 5 task for the UARM-E with four active joints
# (models/uarm_e_4dof.yaml): the same box, the same end-effector goal and a start with
# about the same end-effector position (0.125, 0.366) and arm shape (the last link at
# 1.95 rad, the paper's at 1.8 rad), at rest, 33 mm clear of the box.  Arrive at rest:
# every joint and base rate at most 0.01 rad/s at the end.
model: uarm-e-4dof
start: {q: [0.0, 1.05, 0.3, 0.3, 0.3]}
goal: {end_effector: [0.3766, 0.1142], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.235, 0.367], size: [0.087, 0.052], angle: 0.0}
