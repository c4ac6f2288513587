# The devices of a cell (docs/devices.md): the model, below the cell that holds it.
olp_library(olp_devices olp::devices
  SOURCES device.cpp
  DEPS olp::core)
olp_library(olp_cell olp::cell
  SOURCES cell.cpp
  DEPS olp::robot olp::geometry olp::devices)
