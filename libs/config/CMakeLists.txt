# The localiser's INI file -> every stage's params struct (pm-localize, the on-robot
# program), validated when read; unknown keys are errors.
pm_add_library(config
  SOURCES src/config.cpp
  PUBLIC_DEPS pm::localize pm::replay pm::evaluation pm::sensors pm::vision pm::io)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
