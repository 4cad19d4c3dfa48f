# Decision times of global localisation on the Radish logs (docs/global-localisation.md,
# "Decision times"): built with the benchmarks, run by hand, never by ctest. It drives the
# Localizer through the dataset tests' harness (libs/localize/tests/radish_harness.hpp),
# so its starts and its "correct" are theirs.
pm_add_benchmark(decision_times SOURCES decision_times.cpp
  DEPS pm::localize pm::config pm::evaluation pm::carmen pm::io pm::mapbuild pm::mapfile pm::replay
       pm::sensors)
target_include_directories(decision_times PRIVATE ${PROJECT_SOURCE_DIR}/libs/localize/tests)

# The kidnapped robot over splices spread over the Radish logs (docs/global-localisation.md,
# "Kidnapped robot: >= 10 splices per log"): the same harness, run by hand.
pm_add_benchmark(kidnap_times SOURCES kidnap_times.cpp
  DEPS pm::localize pm::config pm::evaluation pm::carmen pm::io pm::mapbuild pm::mapfile pm::replay
       pm::sensors)
target_include_directories(kidnap_times PRIVATE ${PROJECT_SOURCE_DIR}/libs/localize/tests)

# The same on the RobVigil and MSL simulators (docs/global-localisation.md, "Deciding
# sooner"): simulated runs with their truth, no dataset harness.
pm_add_benchmark(sim_decision_times SOURCES sim_decision_times.cpp
  DEPS pm::localize pm::config pm::evaluation pm::io pm::mapbuild pm::mapfile pm::mrpt_io pm::msl
       pm::vision pm::sensors pm::sim_msl pm::sim_robvigil)
