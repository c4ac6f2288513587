"""Physics: a 3-2-1 pyramid of bricks that stands. Six 60 x 30 x 20 mm bricks are picked from
the table and set down into a pyramid, each upper brick bridging two lower ones by 25 mm."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bricks import place_brick  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
L, W, H = 60.0, 30.0, 20.0
PX, PY = 130.0, 280.0
PICKS = [(-250.0, 150.0), (-250.0, 220.0), (-250.0, 290.0),
         (-170.0, 190.0), (-170.0, 260.0), (-170.0, 330.0)]
PLACES = [(PX - 70, 0.0), (PX, 0.0), (PX + 70, 0.0), (PX - 35, H), (PX + 35, H), (PX, 2 * H)]



c = scenegen.Cell("physics: six bricks into a 3-2-1 pyramid that stands")
c.box("table", 700, 500, 20, 0.0, 250.0, -20.0)
bricks = [c.box(f"brick_{i + 1}", L, W, H, x, y, 0.0, fixed=False) for i, (x, y) in enumerate(PICKS)]
c.floor = "-20"
c.write(os.path.join(HERE, "pyramid.olp"))

p = scenegen.Program(n_objects=len(c.objects))
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
for b, (x, y), (px, pz) in zip(bricks, PICKS, PLACES):
    place_brick(p, (x, y), (px, PY), b, H / 2, pz + H / 2, W)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
p.write(os.path.join(HERE, "pyramid.pts"), "six bricks into a 3-2-1 pyramid (RV-M1)")
