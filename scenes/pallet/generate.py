"""Palletising, the thesis' task: twelve 40 x 40 x 10 mm plates, stacked in a feeder magazine,
are picked from the top of the stack one by one and placed into the 3 x 4 places of a pallet
whose places are kept apart by fixture posts.

Per plate: over the stack, down, close, up; over its place, down, open, up (8 points).
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
N = 12
PLATE, THICK = 40.0, 10.0
FEEDER = (-200.0, 250.0)      # the magazine's centre on the table
FEEDER_BASE = 10.0            # its base plate's height
PALLET = (0.0, 308.0)        # the pallet plate's centre
PALLET_H = 10.0
PITCH = 64.0                  # place to place, both ways: fingers open to 60 stay 6 mm clear
COLS, ROWS = 4, 3             # along X, along Y
GRIP_UP = 5.5                 # tool point above a plate's bottom face: the fingertips stay
                              # clear of the plate below by more than the clearance
ABOVE = 60.0                  # approach height over a grasp or place
OPEN, CLOSED = 60.0, PLATE

# The pallet's places, row by row along X.
PLACES = [(PALLET[0] + (k - (COLS - 1) / 2) * PITCH, PALLET[1] + (r - (ROWS - 1) / 2) * PITCH)
          for r in range(ROWS) for k in range(COLS)]
TITLE = "twelve plates from the feeder magazine into the pallet (RV-M1)"


def make_cell():
    """The cell, and the number of its first plate (plate_01, the bottom of the stack)."""
    c = scenegen.Cell("palletising: twelve plates from a feeder magazine into a 3 x 4 pallet")
    c.box("table", 800, 600, 20, 0.0, 200.0, -20.0)
    c.box("feeder", 60, 60, FEEDER_BASE, FEEDER[0], FEEDER[1], 0.0)
    c.box("pallet", COLS * PITCH, ROWS * PITCH, PALLET_H, PALLET[0], PALLET[1], 0.0)
    # Fixture posts at the corners between places.
    for r in range(ROWS - 1):
        for k in range(COLS - 1):
            c.cylinder(f"post_{r + 1}{k + 1}", 4, 15,
                       PALLET[0] + (k - (COLS - 1) / 2 + 0.5) * PITCH,
                       PALLET[1] + (r - (ROWS - 1) / 2 + 0.5) * PITCH, PALLET_H)
    first_plate = len(c.objects) + 1
    # plate_01 is the bottom of the stack; the top one (plate_12) is picked first.
    for i in range(N):
        c.box(f"plate_{i + 1:02d}", PLATE, PLATE, THICK, FEEDER[0], FEEDER[1], FEEDER_BASE + i * THICK,
              fixed=False)
    c.floor = "-20"
    return c, first_plate


def make_program(c, first_plate):
    """The palletising program: the top plate first, into the places row by row."""
    p = scenegen.Program(n_objects=len(c.objects))
    p.move(0.0, 300.0, 200.0, -90.0, 0.0, OPEN, speed=7)
    froll = scenegen.square_roll(*FEEDER)
    for j in range(N):
        obj = first_plate + N - 1 - j
        gz = FEEDER_BASE + (N - 1 - j) * THICK + GRIP_UP
        x, y = PLACES[j]
        proll = scenegen.square_roll(x, y)
        pz = PALLET_H + GRIP_UP
        p.move(FEEDER[0], FEEDER[1], gz + ABOVE, -90.0, froll, OPEN, speed=7)
        p.move(FEEDER[0], FEEDER[1], gz, -90.0, froll, OPEN, speed=3, accel=0)
        p.grip(CLOSED, hold=obj)
        p.move(FEEDER[0], FEEDER[1], gz + ABOVE, -90.0, froll, CLOSED, speed=3, accel=0)
        p.move(x, y, pz + ABOVE, -90.0, proll, CLOSED, speed=7)
        p.move(x, y, pz, -90.0, proll, CLOSED, speed=3, accel=0)
        p.grip(OPEN, release=obj)
        p.move(x, y, pz + ABOVE, -90.0, proll, OPEN, speed=3, accel=0)
    p.move(0.0, 300.0, 200.0, -90.0, 0.0, OPEN, speed=7)
    return p


if __name__ == "__main__":
    cell, first = make_cell()
    cell.write(os.path.join(HERE, "pallet.olp"))
    make_program(cell, first).write(os.path.join(HERE, "pallet.pts"), TITLE)
