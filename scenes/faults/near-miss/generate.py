"""Fault: the hand passes 2.5 mm over an obstacle. The waist alone turns, the tool pointing
down 40 mm above the table with its fingers open across the radius; the outer finger's tip
sweeps 2.5 mm above a block that stands under its track (clearance 5 mm: a near miss)."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
R, Z = 300.0, 40.0  # the tool point's radius from the waist axis and height
GAP = 2.5
c = scenegen.Cell("fault: the outer finger passes 2.5 mm over a block")
c.box("table", 800, 600, 20, 0.0, 200.0, -20.0)
# The outer finger spans R + 30 .. R + 38 at opening 60; the block lies under it alone.
c.box("obstacle", 20, 16, Z - GAP, 0.0, R + 34.0, 0.0)
c.floor = "-20"
c.write(os.path.join(HERE, "near-miss.olp"))

q = scenegen.solve(0.0, R, Z, -90.0, 0.0)
p = scenegen.Program(n_objects=len(c.objects))
p.joints([-40.0] + q[1:], 60.0, speed=5)
p.joints([40.0] + q[1:], 60.0, speed=5)
p.write(os.path.join(HERE, "near-miss.pts"), "the waist turns the hand over a block (RV-M1)")
