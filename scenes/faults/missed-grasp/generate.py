"""Fault: the grasp point is 5 mm off the block: the hand closes 5 mm above the block's top
face, with nothing between its fingers."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
PICK, PLACE = (-120.0, 280.0), (120.0, 280.0)
c = scenegen.Cell("fault: the hand closes 5 mm above the block")
c.box("table", 600, 500, 20, 0.0, 250.0, -20.0)
block = c.box("block", 30, 30, 30, *PICK, 0.0, fixed=False)
c.floor = "-20"
c.write(os.path.join(HERE, "missed-grasp.olp"))

p = scenegen.Program(n_objects=len(c.objects))
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
# The tool point (the fingertips) 5 mm above the top face, instead of at mid-height (15).
scenegen.pick_and_place(p, PICK, PLACE, block, 35.0, 35.0, 30.0)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
p.write(os.path.join(HERE, "missed-grasp.pts"), "grasp 5 mm above the block (RV-M1)")
