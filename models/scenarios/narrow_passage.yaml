# A harder map for benchmarks: the paper task (same arm, start and goal; see
# paper_task.yaml) with a second box under the paper's one.  Between them is a slot
# 0.071 m high (1.8 link widths; the links are 0.04 m wide) that the end-effector and
# the last link can pass through to swing onto the goal, or the arm goes around the
# lower box the longer way, folding its elbow deeper.  Some goal configurations (the
# elbow-up ones whose last link crosses the lower box) are in collision.
model: uarm-e
start: {q: [0.0, 1.2, 0.6]}
goal: {end_effector: [0.3766, 0.1142], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.235, 0.367], size: [0.087, 0.052], angle: 0.0}   # the paper's
  - box: {center: [0.25, 0.235], size: [0.087, 0.07], angle: 0.0}    # gap 0.341 - 0.270
