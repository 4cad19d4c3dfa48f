# RobVigil end to end on simulated runs in ../shared/datasets/octomap/geb079.bt: the
# scenario through the Localizer, and pm-localize / pm-simulate as a user runs them.
pm_add_test(sim_robvigil_dataset_test
  SOURCES robvigil_test.cpp robvigil_tool_test.cpp
  DEPS pm::sim_robvigil pm::mapbuild pm::mrpt_io pm::localize pm::config pm::localize_tool pm::io
  LABELS dataset
  TIMEOUT 300)
