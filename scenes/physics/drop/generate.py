"""Physics: a 60 mm brick let go 4 mm above the 40 mm support block it is centred on; it drops
the 4 mm and stays, which is more drift than CHECKS settle allows (placement_drift, warn)."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from bricks import brick_on_support  # noqa: E402

brick_on_support(os.path.dirname(os.path.abspath(__file__)), "drop",
                 "a brick let go 4 mm above its support drops onto it and stays", offset_x=0.0, lift=4.0)
