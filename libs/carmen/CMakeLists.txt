# CARMEN logs (.log, .clf, optionally .gz/.bz2): the Radish logs' ODOM, FLASER/RLASER,
# ROBOTLASER1 and RAWLASER lines, whole or streamed a record at a time. Its own library
# beside pm::io (files, INI, TUM, compression, progress, atomic output, numbers) so that a
# newcomer looking for "the CARMEN reader" finds it by name.
pm_add_library(carmen
  SOURCES src/carmen.cpp
  PUBLIC_DEPS pm::io pm::common)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
