# The paper's Section 5 task for the UARM-E with three active joints
# (models/uarm_e_3dof.yaml): the same box, the same end-effector goal and a start with
# about the same end-effector position (0.123, 0.375) and arm shape (the last link at
# 1.9 rad, the paper's at 1.8 rad), at rest, 34 mm clear of the box.  Arrive at rest:
# every joint and base rate at most 0.01 rad/s at the end.
model: uarm-e-3dof
start: {q: [0.0, 1.1, 0.4, 0.4]}
goal: {end_effector: [0.3766, 0.1142], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.235, 0.367], size: [0.087, 0.052], angle: 0.0}
