# pm-localize end to end: a synthetic run with ground truth and every bad input (unit),
# the command line, and the accuracy targets on the real logs (dataset).
find_package(MRPT 2.5 REQUIRED COMPONENTS io serialization obs)

pm_add_test(localize_tool_unit_test
  SOURCES tool_test.cpp options_test.cpp
  DEPS pm::localize_tool pm::sim pm::mapfile pm::io mrpt::io mrpt::serialization mrpt::obs
  LABELS unit)

# dataset_test: the accuracy targets; fault_dataset_test: odometry and sensor faults
# injected into the Radish logs (docs/odometry-faults.md).
pm_add_test(localize_tool_dataset_test
  SOURCES dataset_test.cpp fault_dataset_test.cpp
  DEPS pm::localize_tool pm::mapbuild pm::io
  LABELS dataset
  TIMEOUT 300)
