# The devices of a cell on the program's clock (docs/devices.md); their model is the cell's
# (engine/cell/device.hpp).
# The devices on the program's clock, above the cell and its geometry.
olp_library(olp_device_clock olp::device_clock
  SOURCES clock.cpp
  DEPS olp::cell olp::geometry)
# The devices as a Movemaster run's I/O, above the interpreter, and the world they make for
# the vetter (vetted_world.cpp).
olp_library(olp_device_io olp::device_io
  SOURCES device_io.cpp vetted_world.cpp
  DEPS olp::device_clock olp::movemaster olp::report olp::vet)
