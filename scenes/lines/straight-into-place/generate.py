"""The program of ../joint-into-place with every move down and up a straight line (L points):
the plate goes straight down between the jaws (see ../place.py)."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import place  # noqa: E402

place.place_scene(os.path.dirname(os.path.abspath(__file__)), "straight-into-place",
                  "a plate set down into a tight place along straight lines", lines=True)
