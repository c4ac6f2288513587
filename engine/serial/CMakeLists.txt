olp_library(olp_serial olp::serial
  SOURCES serial_port.cpp pty.cpp
  DEPS olp::core)
