"""Fault: a 2 mm plate that the closed fingers cross at full waist speed between two frames of
a 30 frames-per-second animation: no frame shows the fingers inside the plate, the continuous
check must still find the collision. The waist alone turns; the fingers close across the
direction of motion."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
R, Z = 380.0, 100.0  # the tool point's radius from the waist axis and height

c = scenegen.Cell("fault: a 2 mm plate crossed between two animation frames")
c.box("table", 900, 700, 20, 0.0, 200.0, -20.0)
# 2 mm along the motion, 30 mm across it, spanning the fingers' height (100 .. 135) but not
# the hand body's (from 135 up).
c.box("sheet", 2, 30, 20, 0.0, R, Z + 5.0, )
c.floor = "-20"
c.write(os.path.join(HERE, "thin-plate.olp"))

q = scenegen.solve(0.0, R, Z, -90.0, 90.0)
p = scenegen.Program(n_objects=len(c.objects))
p.joints([-60.0] + q[1:], 0.0, speed=9)
p.joints([60.0] + q[1:], 0.0, speed=9)
p.write(os.path.join(HERE, "thin-plate.pts"), "the closed hand swept through a thin plate (RV-M1)")
