# pm::global: each rule of Initial Position Computation on constructed hypothesis sets,
# and global localisation on a robot driving through a pm::sim world.
pm_add_test(global_unit_test
  SOURCES rules_test.cpp global_sim_test.cpp threads_test.cpp params_test.cpp first_cycle_test.cpp
    window_test.cpp
  DEPS pm::global pm::sim
  LABELS unit)
