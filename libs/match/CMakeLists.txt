# Perfect Match with RPROP (METHOD §2). Depends on Eigen and the field interface only.
pm_add_library(match
  SOURCES src/perfect_match.cpp src/cost_kernels.cpp
  PUBLIC_DEPS pm::field pm::common Eigen3::Eigen)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
# The scalar and AVX2 cost sums do the same float operations in the same order; no fused
# multiply-add contraction, even in a build with -march=native, keeps them bit-equal.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/cost_kernels.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
