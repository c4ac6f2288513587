"""Physics: the arm reaching out low, the waist turns from one side of the table to the other;
the forearm runs into a free 40 x 40 x 100 mm box standing in its way and pushes it. Nothing is
grasped: the box is moved while nobody holds it (disturbed, fail), and the forearm's pass
through where it stood is a collision."""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
B, H = 40.0, 100.0          # the box: B x B x H
BOX_R = 240.0              # its distance from the robot's axis, under the forearm
TOOL_R, TOOL_Z, PITCH = 468.0, 116.0, 20.0  # the tool while sweeping: the arm reaching out low
SWEEP = 100.0              # the waist turns from +SWEEP to -SWEEP degrees


def at(angle, r):
    """Controller X Y at `r` mm from the axis, `angle` degrees from +Y towards -X."""
    a = math.radians(angle)
    return -r * math.sin(a), r * math.cos(a)


c = scenegen.Cell("physics: the forearm pushes a free box away while the waist turns")
c.box("table", 700, 500, 20, 0.0, 250.0, -20.0)
box = c.box("box", B, B, H, *at(0.0, BOX_R), 0.0, fixed=False)
c.floor = "-20"
c.write(os.path.join(HERE, "sweep.olp"))

p = scenegen.Program(n_objects=len(c.objects))
p.move(*at(SWEEP, TOOL_R), TOOL_Z + 150.0, PITCH, 0.0, 60.0)
p.move(*at(SWEEP, TOOL_R), TOOL_Z, PITCH, 0.0, 60.0, speed=3, accel=0)
p.move(*at(-SWEEP, TOOL_R), TOOL_Z, PITCH, 0.0, 60.0, speed=5)
p.move(*at(-SWEEP, TOOL_R), TOOL_Z + 150.0, PITCH, 0.0, 60.0, speed=3, accel=0)
p.write(os.path.join(HERE, "sweep.pts"), "the forearm pushes a free box away while the waist turns (RV-M1)")
