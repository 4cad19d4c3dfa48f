# Streaming localiser (Position Tracking now, Initial Position Computation next).
# No I/O; Eigen and the project's core libraries only.
pm_add_library(localize
  SOURCES src/tracker.cpp
  PUBLIC_DEPS pm::match pm::track pm::field pm::common)
