"""The thesis' sample in RS form (rs-sample) with its second placement set 2 mm into its
supports, twice the cell's tolerance of 1 mm: a collision of the held brick with the bricks
below, not contact."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import rsform  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

rsform.write_sample_cell(HERE, "rs-sample-deep",
                         "RS form: the thesis' sample with a brick set 2 mm into its supports")
p, reached = rsform.sample_program([0.3, 2.0, 0.3])
print("depths into the supports (mm):", ", ".join(f"{d:.3f}" for d in reached))
p.write(os.path.join(HERE, "rs-sample-deep.pts"),
        "the thesis' sample with a brick set 2 mm into its supports (RV-M1)")
