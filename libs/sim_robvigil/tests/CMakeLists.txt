pm_add_test(robvigil_scenario_test
  SOURCES robvigil_test.cpp
  DEPS pm::sim_robvigil pm::mapbuild pm::mrpt_io pm::global pm::localize_tool pm::io
  LABELS dataset
  TIMEOUT 300)
