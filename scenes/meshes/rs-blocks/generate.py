"""A cell in RS's own form: the blocks come from one BYU file named by a bare PATH in OBJECT
GEOMETRY, every part of it an object (free, at the identity pose: each part's vertices are
where the block stands). Three 30 mm blocks in a row with 10 mm gaps are picked one by one and
set down in a row on the other side of the table, again 10 mm apart; the fingers close across
the rows, so the open fingers stand 15 mm from the neighbours."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import rsform  # noqa: E402  (also puts scenes/ and scenes/physics on the path)
import bricks  # noqa: E402
import scenegen  # noqa: E402
from rsform import ABOVE, CLOSED, GAP, OPEN, ROW, SIZE  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
PLACES = [(100.0 + i * (SIZE + GAP), 250.0) for i in range(3)]

c = rsform.write_cell(HERE, "rs-blocks", "RS form: three blocks from a BYU file, every part an object, row to row")

p = scenegen.Program(n_objects=len(c.objects))
p.move(0.0, 300.0, 150.0, -90.0, 0.0, OPEN, speed=7)
for i, (pick, place) in enumerate(zip(ROW, PLACES)):
    bricks.place_brick(p, pick, place, i + 2, SIZE / 2, SIZE / 2, CLOSED, OPEN, ABOVE)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, OPEN, speed=7)
p.write(os.path.join(HERE, "rs-blocks.pts"), "three blocks from one row into another (RV-M1)")
