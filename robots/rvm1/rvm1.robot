# Mitsubishi RV-M1 (Movemaster EX): the thesis' frame assignment (Craig's modified D-H),
# the manufacturer's ranges and top speeds, the HM-01 hand. See docs/rvm1.md.
ROBOT NAME
RVM1

JOINTS
# n  alpha(i-1)  a(i-1)  d(i)  theta_offset  type  min   max   vmax(deg/s)  name
  1    0          0      300   0             R    -150   150   120          waist
  2   90          0        0   0             R     -30   100    72          shoulder
  3    0        250        0   0             R    -110     0   109          elbow
  4    0        160        0   0             R       0   180   100          wrist_pitch
  5   90          0        0   0             R    -180   180   163          wrist_roll

TOOL
# 72 mm from the pitch axis to the flange plus the 107 mm HM-01 hand, z flipped
0 0 179 0 0 180

GRIPPER
stroke 60
time 0.5
open_at 60

ACCELERATION
# no manufacturer figures: time to reach top speed under SP n,H and SP n,L
high 0.2
low 0.4

CONTROLLER FRAME
# {0} in the controller's coordinates: with theta1 = 0 the arm points along controller +Y
0 0 0 90 0 0

CONTROLLER POSITIONS
# joints (deg) NT and OG move to: olp's choice, not the manufacturer's figures (docs/rvm1.md)
nest    0  90  -90  90  0
origin  0  60  -90  30  0

IK
rvm1

DIALECTS
rvm1-basic movemaster

LINKS
# name         frame  x    y   z     rz ry rx   shape             (primitives: frame at the
#                                                                  centre of the bottom face)
base             0     0    0    0    0  0  0    cylinder 90 100
waist            1     0    0 -200    0  0  0    cylinder 70 190
upper_arm        2   -30    0    0    0 90  0    box 60 70 290
forearm          3   -25    0    0    0 90  0    box 56 60 150
wrist            4     0    0  -32    0  0  0    cylinder 32 64
flange           5     0    0   32    0  0  0    cylinder 25 40
hand             T     0    0   35    0  0  0    box 80 40 72
finger_left      T     4    0    0    0  0  0    box 8 20 35   slide 1
finger_right     T    -4    0    0    0  0  0    box 8 20 35   slide -1

VISUAL
# What the arm looks like (drawn only; vetting checks LINKS): meshes built from the RV-M1's
# dimensions by assets/generate.py, each inside its link's shape above.
materials ../../assets/materials.txt
# link         x   y  z  rz  ry rx   shape                                material
base           0   0  0   0   0  0   ../../assets/rvm1/base.byu           rvm1_grey
waist          0   0  0   0   0  0   ../../assets/rvm1/waist.byu          rvm1_ivory
waist          0   0  0   0   0  0   ../../assets/rvm1/shoulder.byu       rvm1_ivory
upper_arm      0   0  0   0   0  0   ../../assets/rvm1/upper_arm.byu      rvm1_ivory
forearm        0   0  0   0   0  0   ../../assets/rvm1/elbow.byu          rvm1_dark
forearm        0   0  0   0   0  0   ../../assets/rvm1/forearm.byu        rvm1_ivory
wrist          0   0  0   0   0  0   ../../assets/rvm1/wrist.byu          rvm1_dark
flange         0   0  0   0   0  0   ../../assets/rvm1/flange.byu         hand_metal
hand           0   0  0   0   0  0   ../../assets/rvm1/hand.byu           hand_metal
finger_left    4   0  0   0   0  0   ../../assets/rvm1/finger.byu         finger_black
finger_right  -4   0  0 180   0  0   ../../assets/rvm1/finger.byu         finger_black
