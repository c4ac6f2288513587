"""A CAD part as a user brings it: a hexagonal nut blank (30 mm across the flats, 30 high) in
an ASCII STL file, in its own frame (the centre of its bottom face). The hand closes on two
flats, carries the part over a 60 mm wall and sets it down on the far side, where it settles."""

import math
import os
import sys

SCENES = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, SCENES)
sys.path.insert(0, os.path.join(SCENES, "physics"))
import bricks  # noqa: E402
import meshgen  # noqa: E402
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
FLATS, H = 30.0, 30.0
R = FLATS / 2 / math.cos(math.radians(30))  # corner radius; flats face +-y
hexagon = [(R * math.cos(math.radians(60 * k)), R * math.sin(math.radians(60 * k))) for k in range(6)]
meshgen.write_stl(os.path.join(HERE, "part.stl"), "nut_blank", meshgen.prism(hexagon, H))

PICK, PLACE = (-150.0, 250.0), (150.0, 250.0)
ABOVE = 80.0
c = scenegen.Cell("an STL part carried over a wall")
c.box("table", 600, 500, 20, 0.0, 200.0, -20.0)
c.box("wall", 20, 200, 60, 0.0, 250.0, 0.0)
part = c.mesh("nut", "part.stl", PICK[0], PICK[1], 0.0, fixed=False)
c.floor = "-20"
c.write(os.path.join(HERE, "stl-part.olp"))

p = scenegen.Program(n_objects=len(c.objects))
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0, speed=7)
bricks.place_brick(p, PICK, PLACE, part, H / 2, H / 2, FLATS, 60.0, ABOVE)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0, speed=7)
p.write(os.path.join(HERE, "stl-part.pts"), "an STL part carried over a wall (RV-M1)")
