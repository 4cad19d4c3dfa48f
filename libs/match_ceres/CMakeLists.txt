# The only place Ceres is used: a cross-check of RPROP (tests, --optimizer ceres).
pm_add_library(match_ceres
  SOURCES src/ceres_matcher.cpp
  PUBLIC_DEPS pm::field pm::common
  PRIVATE_DEPS Ceres::ceres)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
