"""Physics: a 60 mm brick set down on a 40 mm support block with 50 mm of it beyond the
block's edge; it tips off and falls to the table (dropped)."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bricks import brick_on_support  # noqa: E402

brick_on_support(os.path.dirname(os.path.abspath(__file__)), "overhang",
                 "a brick set down so far over its support's edge that it falls", offset_x=40.0, lift=0.0)
