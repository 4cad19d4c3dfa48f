# Synthetic worlds and laser scans (ground truth for tests and benchmarks). Eigen only.
pm_add_library(sim
  SOURCES src/world.cpp
  PUBLIC_DEPS pm::field pm::common Eigen3::Eigen)
