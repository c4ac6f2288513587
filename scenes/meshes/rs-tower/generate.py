"""The thesis' block task in RS's own form: the blocks come from one BYU file named by a bare
PATH in OBJECT GEOMETRY, every part of it a free object. Three 30 mm blocks in a row with
10 mm gaps are stacked one on another into a tower; each block is set down face to face on
the one below, mesh on mesh, and physics settles it there."""

import os
import sys

SCENES = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, SCENES)
sys.path.insert(0, os.path.join(SCENES, "physics"))
import bricks  # noqa: E402
import meshgen  # noqa: E402
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SIZE, GAP = 30.0, 10.0
ROW = [(-200.0 + i * (SIZE + GAP), 250.0) for i in range(3)]
TOWER = (100.0, 250.0)
ABOVE = 80.0
OPEN, CLOSED = 60.0, SIZE

meshgen.write_byu(os.path.join(HERE, "blocks.byu"),
                  [meshgen.box(SIZE, SIZE, SIZE, meshgen.pose(x, y, 0.0)) for x, y in ROW])

c = scenegen.Cell("RS form: three blocks from a BYU file, stacked into a tower")
c.box("table", 600, 500, 20, 0.0, 200.0, -20.0)
c.parts("blocks.byu", ["block_a", "block_b", "block_c"])
c.floor = "-20"
c.write(os.path.join(HERE, "rs-tower.olp"))

p = scenegen.Program(n_objects=len(c.objects))
p.move(0.0, 300.0, 150.0, -90.0, 0.0, OPEN, speed=7)
for i, pick in enumerate(ROW):
    bricks.place_brick(p, pick, TOWER, i + 2, SIZE / 2, SIZE / 2 + i * SIZE, CLOSED, OPEN, ABOVE)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, OPEN, speed=7)
p.write(os.path.join(HERE, "rs-tower.pts"), "three blocks stacked into a tower (RV-M1)")
