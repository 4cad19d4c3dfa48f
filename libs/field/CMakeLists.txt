# Distance and gradient fields (METHOD §1), 2D and the tilting laser's 3D. Depends on Eigen alone.
pm_add_library(field
  SOURCES src/edt.cpp src/grid2d.cpp src/grid3d.cpp
  PUBLIC_DEPS pm::common Eigen3::Eigen)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
