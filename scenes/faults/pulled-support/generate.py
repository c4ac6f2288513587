"""Fault: a part's support is pulled from under it. A 30 mm block rests on the far end of a
160 mm bar lying on the table; the robot grasps the bar's near end and slides it 120 mm along
the table in a straight line, the block's side of it first, at full speed. Nothing the robot
holds presses into the block: its support is pulled from under it faster than friction can
carry it along (the block's friction 0.1, its grip on the bar 0.22: at most 2.2 m/s^2), and it
falls from the bar onto the table. (At speed 3 and friction 0.5 the bar carried the block
along, as a tray carries a cup, to rest on the bar's end.)"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
c = scenegen.Cell("fault: a bar is slid out from under the block resting on it")
c.box("table", 700, 500, 20, 0.0, 250.0, -20.0)
bar = c.box("bar", 30, 160, 30, -100.0, 330.0, 0.0, fixed=False)
block = c.box("block", 30, 30, 30, -100.0, 380.0, 30.0, fixed=False)
c.friction[block] = 0.1
c.floor = "-20"
c.write(os.path.join(HERE, "pulled-support.olp"))

p = scenegen.Program(n_objects=len(c.objects))
x, y = -100.0, 275.0
roll = scenegen.square_roll(x, y) - 90.0  # the fingers across the bar's 30 mm width
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0, speed=7)
p.move(x, y, 15 + 80, -90.0, roll, 60.0, speed=7)
p.move(x, y, 15, -90.0, roll, 60.0, speed=3, accel=0)
p.grip(30.0, hold=bar)
p.move(x + 120, y, 15, -90.0, roll, 30.0, speed=9, accel=1, line=True)
p.grip(60.0, release=bar)
p.move(x + 120, y, 15 + 80, -90.0, roll, 60.0, speed=3, accel=0)
p.write(os.path.join(HERE, "pulled-support.pts"), "a bar slid out from under a block (RV-M1)")
