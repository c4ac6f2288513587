"""Physics: a 60 mm brick let go 4 mm above the 40 mm support block it is centred on; it drops
the 4 mm and stays, which is more drift than CHECKS settle allows (placement_drift, warn)."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import scenegen  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bricks import place_brick  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
L, W, H = 60.0, 30.0, 20.0
S = 40.0  # the support block: S x S x S
PX, PY = 130.0, 280.0
PICK = (-250.0, 220.0)

c = scenegen.Cell("physics: a brick let go 4 mm above its support drops onto it and stays")
c.box("table", 700, 500, 20, 0.0, 250.0, -20.0)
c.box("support", S, S, S, PX, PY, 0.0)
brick = c.box("brick", L, W, H, *PICK, 0.0, fixed=False)
c.floor = "-20"
c.write(os.path.join(HERE, "drop.olp"))

p = scenegen.Program(n_objects=len(c.objects))
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
place_brick(p, PICK, (PX, PY), brick, H / 2, S + 4 + H / 2, W)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, 60.0)
p.write(os.path.join(HERE, "drop.pts"), "a brick let go 4 mm above its support drops onto it and stays (RV-M1)")
