# Distance and gradient fields (METHOD §1). Depends on Eigen alone.
pm_add_library(field
  SOURCES src/edt.cpp src/grid2d.cpp
  PUBLIC_DEPS pm::common Eigen3::Eigen)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
