"""Fault: the hand folded back into the robot's own arm. Every point is inside the joint
ranges; at the last one the elbow and the wrist pitch fold the hand back until a finger runs into
the waist."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
FOLD = [float(v) for v in os.environ.get("FOLD", "0,40,-110,0,0").split(",")]
c = scenegen.Cell("fault: a finger folded into the robot's own waist")
c.box("table", 600, 500, 20, 0.0, 250.0, -20.0)
c.floor = "-20"
c.write(os.path.join(HERE, "self-collision.olp"))

p = scenegen.Program(n_objects=len(c.objects))
p.joints([0.0, 60.0, -60.0, 90.0, 0.0], 60.0, speed=5)
p.joints(FOLD, 60.0, speed=3, accel=0)
p.write(os.path.join(HERE, "self-collision.pts"), "the elbow and wrist fold a finger into the waist (RV-M1)")
