# The paper's Section 5 task: UARM-E with two active joints, one rectangular obstacle,
# goal region of 0.01 m around the end-effector goal, arriving at rest (every joint and
# base rate at most 0.01 rad/s at the end: the paper's goal tree is rooted at rest).
# This variant also asks for the final base attitude: theta_1 = 1.55 +- 0.05 rad.
model: uarm-e
start: {q: [0.0, 1.2, 0.6]}
goal: {end_effector: [0.3766, 0.1142], tolerance: 0.01, max_rate: 0.01,
       base_attitude: 1.55, attitude_tolerance: 0.05}
obstacles:
  - box: {center: [0.235, 0.367], size: [0.087, 0.052], angle: 0.0}
