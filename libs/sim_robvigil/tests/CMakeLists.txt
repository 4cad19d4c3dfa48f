# RobVigil end to end on simulated runs in ../shared/datasets/octomap/geb079.bt.
pm_add_test(robvigil_scenario_test
  SOURCES robvigil_test.cpp
  DEPS pm::sim_robvigil pm::mapbuild pm::mrpt_io pm::localize pm::config pm::io
  LABELS dataset
  TIMEOUT 300)
pm_add_test(robvigil_tool_test
  SOURCES robvigil_tool_test.cpp
  DEPS pm::sim_robvigil pm::mapbuild pm::mrpt_io pm::localize pm::config pm::localize_tool pm::io
  LABELS dataset
  TIMEOUT 300)
