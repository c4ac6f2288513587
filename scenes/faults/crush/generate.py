"""Fault: the hand closes to 24 mm on a 30 mm block (3 mm into each side)."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
PICK, PLACE = (-120.0, 280.0), (120.0, 280.0)
c = scenegen.Cell("fault: the hand closes to 24 mm on a 30 mm block")
c.box("table", 600, 500, 20, 0.0, 250.0, -20.0)
block = c.box("block", 30, 30, 30, *PICK, 0.0, fixed=False)
c.floor = "-20"
c.write(os.path.join(HERE, "crush.olp"))

p = scenegen.Program(n_objects=len(c.objects))
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
scenegen.pick_and_place(p, PICK, PLACE, block, 15.0, 15.0, 24.0)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
p.write(os.path.join(HERE, "crush.pts"), "closing to 24 mm on a 30 mm block (RV-M1)")
