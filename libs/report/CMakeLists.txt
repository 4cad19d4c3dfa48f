# pm-localize --report: the pictures of a run (errors against distance, trajectories and
# hypotheses over the map), drawn by pm::plot and written atomically.
pm_add_library(report
  SOURCES src/report.cpp
  PUBLIC_DEPS pm::evaluation pm::global pm::field
  PRIVATE_DEPS pm::plot pm::io)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
