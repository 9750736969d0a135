# Two arms on one base (models/uarm_e_2arm.yaml): arm a's end-effector to a point, arm b
# free, and the base held within +-0.05 rad over the whole motion.  Moving arm a alone
# (its joints straight to an inverse-kinematics solution, arm b still) turns the base by
# 0.39 rad: arm b has to take that momentum back.  Arrive at rest.
model: uarm-e-2arm
start: {q: [0.0, 1.2, 0.6, -1.2, -0.6]}
goal:
  end_effector: {a3: [0.45, 0.05]}
  tolerance: 0.01
  max_rate: 0.01
path:
  base_attitude: [-0.05, 0.05]
