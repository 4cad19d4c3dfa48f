# Initial Position Computation (METHOD §4) and the localiser that hands over to Position
# Tracking and back. No I/O; Eigen and the project's core libraries only.
pm_add_library(global
  SOURCES src/rules.cpp src/global_localizer.cpp src/localizer.cpp
  PUBLIC_DEPS pm::localize pm::match pm::track pm::field pm::common)
