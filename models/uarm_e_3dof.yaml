# UARM-E free-floating planar arm configured with three active joints (the arm "can be
# configured with up to six active joints", the paper's Section 1).
# The base is that of models/uarm_e.yaml (Table 2).  The links are NOT measured: they are
# plausible numbers for the test bed, chosen as follows:
# * lengths L + R 0.18, 0.16, 0.14 m: 0.48 m of arm, about the 0.47 m of the two Table 2
#   links, so the reach (the DEM's sum of W, 0.495 m against 0.492 m) stays similar;
# * masses 0.95, 0.85, 0.70 kg: the Table 2 links' ~5 kg per metre of arm plus ~0.1 kg
#   for the extra joint module (2.50 kg of links against 2.39 kg);
# * inertias 0.22 m (L + R)^2: the ratio of the Table 2 links (0.20 and 0.25; a thin rod
#   would be 1/12), rounded;
# * the CoM at 55 % of the length on the inner links, 48 % on the last (Table 2: 56 %, 48 %);
# * torque limits chosen so that each joint's largest acceleration (free-floating, arm
#   straight, at rest) spans the range of the two-joint UARM-E's, 6.3 to 11.5 rad/s^2:
#   6.5, 9.5, 11.5 rad/s^2 (the planner's dt, edge length and rate bound suit both).
# Shapes, joint limits: as models/uarm_e.yaml (0.04 m wide links, +-2.5 rad).
name: uarm-e-3dof
description: UnderActuated Robot Arm-E, base + 3 links (plausible link parameters)
bodies:                     # base first, then the links in chain order
  - name: base
    mass: 4.780             # kg (Table 2)
    inertia: 0.0404         # kg m^2, about the CoM, z axis
    L: 0.0                  # m
    R: 0.150                # m, base CoM -> joint 2
    shape: {box: [0.30, 0.30]}
  - name: link2
    mass: 0.95
    inertia: 0.00677
    L: 0.100
    R: 0.080
    shape: {width: 0.04}
    joint_limits: [-2.5, 2.5]   # rad, relative angle
    torque_limit: 0.06          # N m
  - name: link3
    mass: 0.85
    inertia: 0.00479
    L: 0.088
    R: 0.072
    shape: {width: 0.04}
    joint_limits: [-2.5, 2.5]
    torque_limit: 0.04
  - name: link4
    mass: 0.70
    inertia: 0.00302
    L: 0.067
    R: 0.073
    shape: {width: 0.04}    # rectangle from joint 4 to the end-effector
    joint_limits: [-2.5, 2.5]
    torque_limit: 0.025
