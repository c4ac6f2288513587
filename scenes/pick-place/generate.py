"""The bundled pick-and-place: three 30 mm wooden blocks from the table into a tower.

Over, down, close, up; over the tower, down, open, up: the thesis' block-stacking task.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import scenegen  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
BLOCKS = [(-160.0, 220.0), (-60.0, 290.0), (-180.0, 320.0)]  # on the table, z = 0
TOWER = (150.0, 250.0)
SIZE = 30.0
ABOVE = 80.0  # approach height over the grasp or place point
OPEN, CLOSED = 60.0, 30.0  # the hand's full stroke; the blocks' width

p = scenegen.Program(n_objects=4)  # table, block_a, block_b, block_c
p.move(0.0, 300.0, 150.0, -90.0, 0.0, OPEN, speed=7)
for i, (x, y) in enumerate(BLOCKS):
    obj = i + 2
    roll = scenegen.square_roll(x, y)
    grasp_z = SIZE / 2
    p.move(x, y, grasp_z + ABOVE, -90.0, roll, OPEN, speed=7)
    p.move(x, y, grasp_z, -90.0, roll, OPEN, speed=3, accel=0)
    p.grip(CLOSED, hold=obj)
    p.move(x, y, grasp_z + ABOVE, -90.0, roll, CLOSED, speed=3, accel=0)
    tx, ty = TOWER
    troll = scenegen.square_roll(tx, ty)
    place_z = SIZE * i + SIZE / 2
    p.move(tx, ty, place_z + ABOVE, -90.0, troll, CLOSED, speed=7)
    p.move(tx, ty, place_z, -90.0, troll, CLOSED, speed=3, accel=0)
    p.grip(OPEN, release=obj)
    p.move(tx, ty, place_z + ABOVE, -90.0, troll, OPEN, speed=3, accel=0)
p.move(0.0, 300.0, 150.0, -90.0, 0.0, OPEN, speed=7)
p.write(os.path.join(HERE, "pick-place.pts"),
        "three wooden blocks from the table into a tower (RV-M1)")
