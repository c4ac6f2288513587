"""Fault: a segment through via points whose spline overshoots the elbow's 0 degree limit,
although every point is in range. The arm reaches up and out, the elbow passing -2 degrees
at two via points; between them the cubic carries it above 0."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
c = scenegen.Cell("fault: a via-point spline overshoots the elbow's range")
c.box("table", 600, 500, 20, 0.0, 250.0, -20.0)
c.floor = "-20"
c.write(os.path.join(HERE, "via-overshoot.olp"))

p = scenegen.Program(n_objects=len(c.objects))
#            waist shoulder elbow wrist roll
p.joints([-40.0, 60.0, -40.0, 80.0, 0.0], 60.0, speed=5)
p.joints([-15.0, 60.0, -2.0, 80.0, 0.0], 60.0, speed=5, via=True)
p.joints([15.0, 60.0, -2.0, 80.0, 0.0], 60.0, speed=5, via=True)
p.joints([40.0, 60.0, -40.0, 80.0, 0.0], 60.0, speed=5)
p.write(os.path.join(HERE, "via-overshoot.pts"), "elbow spline through two vias near 0 (RV-M1)")
