# The Localizer state machine INITIALISING -> TRACKING -> LOST that combines Initial
# Position Computation (pm::global) and Position Tracking (pm::track). No I/O.
pm_add_library(localize
  SOURCES src/lost_rules.cpp src/background_search.cpp src/localizer.cpp
  PUBLIC_DEPS pm::global pm::track pm::field pm::common)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
