# Perfect Match with RPROP (METHOD §2). Depends on Eigen and the field interface only.
pm_add_library(match
  SOURCES src/perfect_match.cpp
  PUBLIC_DEPS pm::field pm::common Eigen3::Eigen)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
