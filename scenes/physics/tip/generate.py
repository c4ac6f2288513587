"""Physics: a 60 mm brick set down on a 20 mm step with its centre 8 mm beyond the step's edge;
it tips over the edge and ends leaning from the edge to the table, tilted about 30 degrees:
tipped over (dropped, fail), though its centre ends lower by less than half its height."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bricks import brick_on_support  # noqa: E402

brick_on_support(os.path.dirname(os.path.abspath(__file__)), "tip",
                 "a brick set down with its centre beyond its support's edge tips over",
                 offset_x=28.0, lift=0.0, support_h=20.0)
