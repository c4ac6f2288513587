"""The thesis' block task in RS's own form: the blocks come from one BYU file named by a bare
PATH in OBJECT GEOMETRY, every part of it a free object. Three 30 mm blocks in a row with
10 mm gaps are stacked one on another into a tower; each block is set down face to face on
the one below, mesh on mesh, and physics settles it there."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import rsform  # noqa: E402  (also puts scenes/ and scenes/physics on the path)
import bricks  # noqa: E402
import scenegen  # noqa: E402
from rsform import ABOVE, CLOSED, OPEN, ROW, SIZE  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TOWER = (100.0, 250.0)

c = rsform.write_cell(HERE, "rs-tower", "RS form: three blocks from a BYU file, stacked into a tower")

p = scenegen.Program(n_objects=len(c.objects))
p.move(0.0, 300.0, 150.0, -90.0, 0.0, OPEN, speed=7)
for i, pick in enumerate(ROW):
    bricks.place_brick(p, pick, TOWER, i + 2, SIZE / 2, SIZE / 2 + i * SIZE, CLOSED, OPEN, ABOVE)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, OPEN, speed=7)
p.write(os.path.join(HERE, "rs-tower.pts"), "three blocks stacked into a tower (RV-M1)")
