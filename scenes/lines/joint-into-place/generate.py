"""A plate set down between two fixture jaws 0.5 mm away on either side, by joint-space moves:
on its way down the plate bows along the reach and runs into a jaw (see ../place.py)."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import place  # noqa: E402

place.place_scene(os.path.dirname(os.path.abspath(__file__)), "joint-into-place",
                  "a plate set down into a tight place by joint moves", lines=False)
