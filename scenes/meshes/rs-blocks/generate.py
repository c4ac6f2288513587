"""A cell in RS's own form: the blocks come from one BYU file named by a bare PATH in OBJECT
GEOMETRY, every part of it an object (free, at the identity pose: each part's vertices are
where the block stands). Three 30 mm blocks in a row with 10 mm gaps are picked one by one and
set down in a row on the other side of the table, again 10 mm apart; the fingers close across
the rows, so the open fingers stand 15 mm from the neighbours."""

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
PLACES = [(100.0 + i * (SIZE + GAP), 250.0) for i in range(3)]
ABOVE = 80.0
OPEN, CLOSED = 60.0, SIZE

meshgen.write_byu(os.path.join(HERE, "blocks.byu"),
                  [meshgen.box(SIZE, SIZE, SIZE, meshgen.pose(x, y, 0.0)) for x, y in ROW])

c = scenegen.Cell("RS form: three blocks from a BYU file, every part an object, row to row")
c.box("table", 600, 500, 20, 0.0, 200.0, -20.0)
c.parts("blocks.byu", ["block_a", "block_b", "block_c"])
c.floor = "-20"
c.write(os.path.join(HERE, "rs-blocks.olp"))

p = scenegen.Program(n_objects=len(c.objects))
p.move(0.0, 300.0, 150.0, -90.0, 0.0, OPEN, speed=7)
for i, (pick, place) in enumerate(zip(ROW, PLACES)):
    bricks.place_brick(p, pick, place, i + 2, SIZE / 2, SIZE / 2, CLOSED, OPEN, ABOVE)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, OPEN, speed=7)
p.write(os.path.join(HERE, "rs-blocks.pts"), "three blocks from one row into another (RV-M1)")
