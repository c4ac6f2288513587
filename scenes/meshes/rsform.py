"""What the RS-form scenes share: three 30 mm blocks in a row with 10 mm gaps, written as the
parts of one BYU file that a bare PATH in OBJECT GEOMETRY makes into free objects, on a table."""

import os
import sys

SCENES = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, SCENES)
sys.path.insert(0, os.path.join(SCENES, "physics"))
import meshgen  # noqa: E402
import scenegen  # noqa: E402

SIZE, GAP = 30.0, 10.0
ROW = [(-200.0 + i * (SIZE + GAP), 250.0) for i in range(3)]
ABOVE = 80.0
OPEN, CLOSED = 60.0, SIZE


def write_cell(here, name, title):
    """Writes blocks.byu and `name`.olp into `here`; returns the cell."""
    meshgen.write_byu(os.path.join(here, "blocks.byu"),
                      [meshgen.box(SIZE, SIZE, SIZE, meshgen.pose(x, y, 0.0)) for x, y in ROW])
    c = scenegen.Cell(title)
    c.box("table", 600, 500, 20, 0.0, 200.0, -20.0)
    c.parts("blocks.byu", ["block_a", "block_b", "block_c"])
    c.floor = "-20"
    c.write(os.path.join(here, name + ".olp"))
    return c
