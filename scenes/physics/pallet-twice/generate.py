"""Physics: the pallet task (scenes/pallet) run back and forth: the twelve plates from the
feeder into the pallet, back onto the feeder's stack in the order they came (the program
backwards), and into the pallet again. The plates of the second and third rounds are grasped
where physics let them come to rest; the program passes."""

import importlib.util
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, SCENES)
import scenegen  # noqa: E402

spec = importlib.util.spec_from_file_location("pallet", os.path.join(SCENES, "pallet", "generate.py"))
pallet = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pallet)


def reversed_points(points):
    """The program backwards: the same points in reverse order, each move at the speed it had
    forwards; a grasp becomes a release and a release a grasp."""
    n = len(points)
    out = []
    for k in range(n):
        seg, via, _, _, q, grip, flags, line = points[n - 1 - k]
        nxt = points[min(n - 1, n - k)]  # the forward move out of it
        out.append((seg, via, nxt[2], nxt[3], q, grip, flags, line))
    return out


def concatenated(parts):
    """Programs one after another, the first point of each after the first dropped (it is the
    last of the one before); every point a stop."""
    out = []
    for i, pts in enumerate(parts):
        for p in pts[(0 if i == 0 else 1):]:
            _, _, speed, accel, q, grip, flags, line = p
            out.append((len(out) + 1, 0, speed, accel, q, grip, flags, line))
    return out


cell, first = pallet.make_cell()
cell.title = "physics: the pallet task forwards, backwards and forwards again"
cell.write(os.path.join(HERE, "pallet-twice.olp"))
forward = pallet.make_program(cell, first)
p = scenegen.Program(n_objects=len(cell.objects))
p.points = concatenated([forward.points, reversed_points(forward.points), forward.points])
p.write(os.path.join(HERE, "pallet-twice.pts"),
        "the plates into the pallet, back onto the feeder, into the pallet again (RV-M1)")
