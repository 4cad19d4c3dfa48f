# Distance and gradient fields (METHOD §1), 2D and the tilting laser's 3D. Depends on Eigen alone.
pm_add_library(field
  SOURCES src/distance_field.cpp src/edt.cpp src/grid2d.cpp src/grid3d.cpp src/kernels_avx2.cpp
  PUBLIC_DEPS pm::common Eigen3::Eigen)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
# The scalar and AVX2 lookups do the same float operations in the same order; no fused
# multiply-add contraction, even in a build with -march=native, keeps them bit-equal.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/grid2d.cpp src/grid3d.cpp src/kernels_avx2.cpp
                              PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
