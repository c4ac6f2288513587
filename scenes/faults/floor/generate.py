"""Fault: the tool is driven 5 mm below the floor. No table: the robot stands on the floor
(FLOOR 0) and reaches down to a point under it."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
c = scenegen.Cell("fault: the tool driven below the floor")
c.floor = "0"
c.write(os.path.join(HERE, "floor.olp"))

p = scenegen.Program(n_objects=0)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
p.move(0.0, 300.0, -5.0, -90.0, 0.0, 60.0, speed=3, accel=0)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0, speed=3, accel=0)
p.write(os.path.join(HERE, "floor.pts"), "the tool 5 mm below the floor (RV-M1)")
