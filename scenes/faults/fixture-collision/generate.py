"""Fault: a held part runs into a fixture. A 30 mm block is picked from the table and set
down on a place where a short locating pin stands under the block's footprint, clear of the
fingers: the block's bottom face runs 8 mm into the pin's top."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
PICK, PLACE = (-120.0, 280.0), (120.0, 280.0)
c = scenegen.Cell("fault: the held block is set down onto a fixture pin")
c.box("table", 600, 500, 20, 0.0, 250.0, -20.0)
block = c.box("block", 30, 30, 30, *PICK, 0.0, fixed=False)
# Under the block's centre at the place: 8 mm tall, 4 mm radius, far from the fingers.
c.cylinder("pin", 4, 8, *PLACE, 0.0)
c.floor = "-20"
c.write(os.path.join(HERE, "fixture-collision.olp"))

p = scenegen.Program(n_objects=len(c.objects))
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
scenegen.pick_and_place(p, PICK, PLACE, block, 15.0, 15.0, 30.0)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
p.write(os.path.join(HERE, "fixture-collision.pts"), "block set down onto a pin (RV-M1)")
