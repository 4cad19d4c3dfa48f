# Position Tracking EKF (METHOD §3). Eigen only.
pm_add_library(track
  SOURCES src/ekf.cpp
  PUBLIC_DEPS pm::common Eigen3::Eigen)
