# UARM-E free-floating planar arm, single arm with two active joints.
# Masses, inertias, L and R: Table 2 of the paper (seed-paper-ffm-rrt).
# Shapes, joint limits and torque limits: the project's choice (docs/model-format.md).
# Everything else (DEM table, URDFs, collision polygons) is derived from this file.
name: uarm-e
description: UnderActuated Robot Arm-E, base + 2 links (Table 2)
bodies:                     # base first, then the links in chain order
  - name: base
    mass: 4.780             # kg
    inertia: 0.0404         # kg m^2, about the CoM, z axis
    L: 0.0                  # m
    R: 0.150                # m, base CoM -> joint 2
    shape: {box: [0.30, 0.30]}
  - name: link2
    mass: 1.380
    inertia: 0.0182
    L: 0.144
    R: 0.111
    shape: {width: 0.04}    # rectangle from joint 2 to joint 3
    joint_limits: [-2.5, 2.5]   # rad, relative angle
    torque_limit: 0.1           # N m
  - name: link3
    mass: 1.011
    inertia: 0.0115
    L: 0.103
    R: 0.112
    shape: {width: 0.04}    # rectangle from joint 3 to the end-effector
    joint_limits: [-2.5, 2.5]
    torque_limit: 0.1
