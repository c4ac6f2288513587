"""What the two straight-line scenes share: a 40 x 40 x 10 mm plate carried from the table into
a tight place on a pallet, between two fixture jaws that leave it 0.5 mm on either side along
the arm's reach. A joint-space move down into the place bows sideways (in the arm's plane) by
more than that; a straight line of the tool point (`L` points) does not.

place_scene() writes the cell and the program into a scene folder; `lines` makes every move
down to or up from the table and the pallet a straight line.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import scenegen  # noqa: E402

PLATE, THICK = 40.0, 10.0
GAP = 0.5                    # mm between the placed plate and each jaw
PICK = (-150.0, 250.0)       # the plate on the table
PLACE = (0.0, 320.0)         # the place on the pallet, straight ahead of the waist
PALLET_H = 10.0
JAW_H = 25.0                 # the jaws stand this high above the pallet
GRIP_UP = 5.5                # tool point above the plate's bottom face
ABOVE = 60.0                 # approach height over the pick and the place
OPEN, CLOSED = 60.0, PLATE


def place_scene(here, name, title, lines):
    c = scenegen.Cell("straight-line moves: " + title)
    c.box("table", 600, 500, 20, 0.0, 250.0, -20.0)
    c.box("pallet", 120, 120, PALLET_H, PLACE[0], PLACE[1], 0.0)
    # The jaws face the place across the reach (along Y): 60 mm wide, 10 mm thick.
    off = PLATE / 2 + GAP + 5.0
    c.box("jaw_near", 60, 10, JAW_H, PLACE[0], PLACE[1] - off, PALLET_H)
    c.box("jaw_far", 60, 10, JAW_H, PLACE[0], PLACE[1] + off, PALLET_H)
    plate = c.box("plate", PLATE, PLATE, THICK, PICK[0], PICK[1], 0.0, fixed=False)
    c.floor = "-20"
    c.write(os.path.join(here, name + ".olp"))

    p = scenegen.Program(n_objects=len(c.objects))
    p.move(0.0, 300.0, 200.0, -90.0, 0.0, OPEN)
    x, y = PICK
    roll = scenegen.square_roll(x, y)
    gz = GRIP_UP
    p.move(x, y, gz + ABOVE, -90.0, roll, OPEN)
    p.move(x, y, gz, -90.0, roll, OPEN, speed=3, accel=0, line=lines)
    p.grip(CLOSED, hold=plate)
    p.move(x, y, gz + ABOVE, -90.0, roll, CLOSED, speed=3, accel=0, line=lines)
    # At the place the fingers close across the reach (roll -90), clear of the jaws.
    x, y = PLACE
    pz = PALLET_H + GRIP_UP
    p.move(x, y, pz + ABOVE, -90.0, -90.0, CLOSED)
    p.move(x, y, pz, -90.0, -90.0, CLOSED, speed=3, accel=0, line=lines)
    p.grip(OPEN, release=plate)
    p.move(x, y, pz + ABOVE, -90.0, -90.0, OPEN, speed=3, accel=0, line=lines)
    p.move(0.0, 300.0, 200.0, -90.0, 0.0, OPEN)
    p.write(os.path.join(here, name + ".pts"), title + " (RV-M1)")
