# pm::localize: the LOST rules one by one, the Localizer state machine (no pose while
# initialising, LOST and back, a wrong compass) in simulation, and global localisation on
# the Radish logs (Intel, FR079) from 50 starts per log and mode as a dataset regression.
pm_add_test(localize_unit_test
  SOURCES lost_rules_test.cpp localizer_sim_test.cpp
  DEPS pm::localize pm::sim
  LABELS unit)

pm_add_test(localize_dataset_test
  SOURCES radish_global_test.cpp
  DEPS pm::localize pm::config pm::replay pm::evaluation pm::mapbuild pm::mapfile pm::io pm::carmen
  LABELS dataset
  TIMEOUT 600)
