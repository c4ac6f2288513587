"""Fault: points the controller would read as another configuration. The arm rises with the
hand tilted back over the waist axis (the tool point 155 mm behind it: given the PD values,
the controller turns the waist half a turn), then stands with the tool straight up 0.6 mm from
the axis (the waist undetermined). Nothing is hit; both points are pd_ambiguous."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
c = scenegen.Cell("fault: the hand tilted back over the waist axis, then on it")
c.box("table", 600, 500, 20, 0.0, 250.0, -20.0)
c.floor = "-20"
c.write(os.path.join(HERE, "pd-ambiguous.olp"))

p = scenegen.Program(n_objects=len(c.objects))
start = scenegen.solve(0.0, 300.0, 150.0, -90.0, 0.0)
p.joints(start, 60.0, speed=5)
p.joints([30.0, 90.0, 0.0, 150.0, 0.0], 60.0, speed=5)  # 179 cos(150 deg): 155 mm behind
p.joints([30.0, 90.0, 0.0, 89.8, 0.0], 60.0, speed=5)   # 179 cos(89.8 deg): 0.6 mm in front
p.joints(start, 60.0, speed=5)
p.write(os.path.join(HERE, "pd-ambiguous.pts"), "the hand over the waist axis (RV-M1)")
