"""The thesis' sample in RS form (its Appendix A): six 40 x 79 x 40 mm bricks at an 80 mm pitch
from one BYU file, all free, the second row stacked onto the first in a 3-2-1 stack by a
program whose joint values are rounded to 0.1 deg, as a teach pendant leaves them. The
rounding leaves each placed brick 0.2 - 0.4 mm into its supports, within the cell's
tolerance of 1 mm: contact, not a collision, and nothing underneath is moved."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import rsform  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

rsform.write_sample_cell(HERE, "rs-sample", "RS form: the thesis' sample, six bricks from a BYU file")
p, reached = rsform.sample_program([0.3, 0.3, 0.3])
print("depths into the supports (mm):", ", ".join(f"{d:.3f}" for d in reached))
p.write(os.path.join(HERE, "rs-sample.pts"), "the thesis' sample: a 3-2-1 stack, joints to 0.1 deg (RV-M1)")
