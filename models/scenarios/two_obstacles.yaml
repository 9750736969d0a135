# A harder map for benchmarks: the paper task (same arm, start and goal; see
# paper_task.yaml) with a second box.  The paper's box blocks the swing with the arm
# stretched out; the second box blocks the other easy route, folding the elbow under the
# first box and unfolding onto the goal from above (it rules out the elbow-up goal
# configurations too).  What is left: fold deeper and reach the goal elbow-down from
# below, or thread between the two boxes (a gap of about 0.14 m).
model: uarm-e
start: {q: [0.0, 1.2, 0.6]}
goal: {end_effector: [0.3766, 0.1142], tolerance: 0.01, max_rate: 0.01}
obstacles:
  - box: {center: [0.235, 0.367], size: [0.087, 0.052], angle: 0.0}   # the paper's
  - box: {center: [0.27, 0.17], size: [0.06, 0.06], angle: 0.0}
