# UARM-E free-floating planar arm configured with four active joints (the arm "can be
# configured with up to six active joints", the paper's Section 1).
# The base is that of models/uarm_e.yaml (Table 2).  The links are NOT measured: they are
# plausible numbers for the test bed, chosen as follows:
# * lengths L + R 0.14, 0.12, 0.11, 0.10 m: 0.47 m of arm, as the two Table 2 links, so
#   the reach (the DEM's sum of W, 0.487 m against 0.492 m) stays similar;
# * masses 0.78, 0.66, 0.58, 0.50 kg: the Table 2 links' ~5 kg per metre of arm plus
#   ~0.05 kg per extra joint module (2.52 kg of links against 2.39 kg);
# * inertias 0.22 m (L + R)^2: the ratio of the Table 2 links (0.20 and 0.25; a thin rod
#   would be 1/12), rounded;
# * the CoM at 55 % of the length on the inner links, 48 % on the last (Table 2: 56 %, 48 %);
# * torque limits chosen so that each joint's largest acceleration (free-floating, arm
#   straight, at rest) spans the range of the two-joint UARM-E's, 6.3 to 11.5 rad/s^2:
#   6.2, 8.2, 9.6, 11.8 rad/s^2 (the planner's dt, edge length and rate bound suit both).
# Shapes, joint limits: as models/uarm_e.yaml (0.04 m wide links, +-2.5 rad).
name: uarm-e-4dof
description: UnderActuated Robot Arm-E, base + 4 links (plausible link parameters)
bodies:                     # base first, then the links in chain order
  - name: base
    mass: 4.780             # kg (Table 2)
    inertia: 0.0404         # kg m^2, about the CoM, z axis
    L: 0.0                  # m
    R: 0.150                # m, base CoM -> joint 2
    shape: {box: [0.30, 0.30]}
  - name: link2
    mass: 0.78
    inertia: 0.00336
    L: 0.078
    R: 0.062
    shape: {width: 0.04}
    joint_limits: [-2.5, 2.5]   # rad, relative angle
    torque_limit: 0.036         # N m
  - name: link3
    mass: 0.66
    inertia: 0.00209
    L: 0.066
    R: 0.054
    shape: {width: 0.04}
    joint_limits: [-2.5, 2.5]
    torque_limit: 0.016
  - name: link4
    mass: 0.58
    inertia: 0.00154
    L: 0.061
    R: 0.049
    shape: {width: 0.04}
    joint_limits: [-2.5, 2.5]
    torque_limit: 0.012
  - name: link5
    mass: 0.50
    inertia: 0.00110
    L: 0.048
    R: 0.052
    shape: {width: 0.04}    # rectangle from joint 5 to the end-effector
    joint_limits: [-2.5, 2.5]
    torque_limit: 0.009
