# pm::global: Initial Position Computation (METHOD §4) and the localiser state machine;
# the compass sources of pm::localize_tool. Synthetic tests on pm::sim worlds, and the
# Radish logs (Intel, FR079) as dataset regressions.
pm_add_test(global_unit_test
  SOURCES rules_test.cpp global_sim_test.cpp
  DEPS pm::global pm::sim
  LABELS unit)

find_package(MRPT 2.5 REQUIRED COMPONENTS io serialization obs)
pm_add_test(global_compass_test
  SOURCES compass_source_test.cpp
  DEPS pm::localize_tool pm::mrpt_io pm::io mrpt::io mrpt::serialization mrpt::obs
  LABELS unit)

pm_add_test(global_dataset_test
  SOURCES radish_global_test.cpp
  DEPS pm::global pm::localize_tool pm::mapbuild pm::mapfile pm::io
  LABELS dataset
  TIMEOUT 600)
