cmake_minimum_required(VERSION 3.22)
project(pm_localize VERSION 0.1.0 LANGUAGES CXX)

# Release by default is set in scripts/setup.sh, never forced here (CONVENTIONS §7).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PM_BUILD_TESTS "Build the ctest suite" ON)
option(PM_BUILD_BENCHMARKS "Build the Google Benchmark programs (never run by ctest)" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(PmLibrary)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)

if(PM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(PM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Where the shared real datasets live (beside the checkout); tests fail, not skip,
# when a dataset they name is missing (CONVENTIONS §5).
set(PM_SHARED_DATASETS "${CMAKE_CURRENT_SOURCE_DIR}/../shared/datasets"
    CACHE PATH "Folder with the shared real datasets")
set(PM_MRPT_DATASETS "/usr/share/mrpt/datasets"
    CACHE PATH "MRPT's sample datasets (Debian package mrpt-common)")

# Each library registers its own tests (libs/<lib>/tests); tests/common holds the shared
# test helpers.
add_subdirectory(libs)
add_subdirectory(apps)
if(PM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
