"""Scenarios shared by the reorientation tests."""

#: a rest goal behind a box (task 1 of benchmarks/bench_reorient.py --targets boxes): every
#: single loop that turns the base far enough sweeps the arm through the box
BOX = {"model": "uarm-e",
       "obstacles": [{"box": {"center": [0.28238498250362637, 0.19398299096950236],
                              "size": [0.08429801911277945, 0.04057662259545673],
                              "angle": 1.4557546044223966}}],
       "start": {"q": [-2.194810594828093, 1.4908451013818813, 1.190184468840005]},
       "goal": {"end_effector": [-0.4084938332601101, -0.14733757673384557],
                "tolerance": 0.01, "max_rate": 0.01}}
