# UARM-E with two arms on one base: arm a (a2, a3) mounted at the base's right face, arm b
# (b2, b3) at its left face pointing the other way.  Each arm is the UARM-E arm of Table 2
# (masses, inertias, L and R of links 2 and 3); the base is the UARM-E base.
# A link's parent defaults to the body listed just before it; mount defaults to the
# parent's far joint at angle 0 (docs/model-format.md, "Trees").
name: uarm-e-2arm
description: UnderActuated Robot Arm-E, base + two arms of 2 links each
bodies:
  - {name: base, mass: 4.780, inertia: 0.0404, L: 0.0, R: 0.150, shape: {box: [0.30, 0.30]}}
  - {name: a2, parent: base, mount: {at: [0.15, 0.0], angle: 0.0}, mass: 1.380,
     inertia: 0.0182, L: 0.144, R: 0.111, shape: {width: 0.04}, joint_limits: [-2.5, 2.5],
     torque_limit: 0.1}
  - {name: a3, mass: 1.011, inertia: 0.0115, L: 0.103, R: 0.112, shape: {width: 0.04},
     joint_limits: [-2.5, 2.5], torque_limit: 0.1}
  - {name: b2, parent: base, mount: {at: [-0.15, 0.0], angle: 3.141592653589793},
     mass: 1.380, inertia: 0.0182, L: 0.144, R: 0.111, shape: {width: 0.04},
     joint_limits: [-2.5, 2.5], torque_limit: 0.1}
  - {name: b3, mass: 1.011, inertia: 0.0115, L: 0.103, R: 0.112, shape: {width: 0.04},
     joint_limits: [-2.5, 2.5], torque_limit: 0.1}
