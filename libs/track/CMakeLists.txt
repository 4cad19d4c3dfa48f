# Position Tracking EKF (METHOD §3). Eigen only.
pm_add_library(track
  SOURCES src/ekf.cpp src/odometry_check.cpp
  PUBLIC_DEPS pm::common Eigen3::Eigen)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
