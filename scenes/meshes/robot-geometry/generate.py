"""A robot drawn from a mesh file: ROBOT GEOMETRY gives the RV-M1's links as the parts of one
BYU file, one part per link in the model's link order, each in its link's frame (the model's
own primitives, faceted, from robots/rvm1/rvm1.robot). The faceted robot picks a block up and
sets it down elsewhere on the table."""

import os
import sys

SCENES = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, SCENES)
sys.path.insert(0, os.path.join(SCENES, "physics"))
import bricks  # noqa: E402
import meshgen  # noqa: E402
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def model_links():
    """The LINKS records of the bundled model: (name, x y z rz ry rx, shape fields)."""
    path = os.path.join(os.path.dirname(SCENES), "robots", "rvm1", "rvm1.robot")
    links, inside = [], False
    for line in open(path):
        line = line.split("#")[0].split()
        if not line:
            continue
        if all(w.isupper() for w in line):  # a section's header: LINKS, or one after it
            inside = line == ["LINKS"]
        elif inside:
            if "slide" in line:
                line = line[:line.index("slide")]
            links.append((line[0], [float(v) for v in line[2:8]], line[8:]))
    return links


parts = []
for name, xyz_rzyx, shape in model_links():
    m = meshgen.pose(*xyz_rzyx)
    if shape[0] == "box":
        parts.append(meshgen.box(*(float(v) for v in shape[1:4]), m=m))
    elif shape[0] == "cylinder":
        parts.append(meshgen.cylinder(float(shape[1]), float(shape[2]), 12, m=m))
    else:
        raise SystemExit(f"link {name}: no mesh for {shape}")
meshgen.write_byu(os.path.join(HERE, "rvm1-links.byu"), parts)

PICK, PLACE = (-150.0, 250.0), (150.0, 250.0)
c = scenegen.Cell("the RV-M1's links from a BYU file (ROBOT GEOMETRY)")
c.robot_geometry = "rvm1-links.byu"
c.box("table", 600, 500, 20, 0.0, 200.0, -20.0)
block = c.box("block", 30, 30, 30, PICK[0], PICK[1], 0.0, fixed=False)
c.floor = "-20"
c.write(os.path.join(HERE, "robot-geometry.olp"))

p = scenegen.Program(n_objects=len(c.objects))
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0, speed=7)
bricks.place_brick(p, PICK, PLACE, block, 15.0, 15.0, 30.0)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0, speed=7)
p.write(os.path.join(HERE, "robot-geometry.pts"), "a block moved by a faceted robot (RV-M1)")
