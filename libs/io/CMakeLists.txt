# Files: INI config, TUM trajectories, atomic output, progress bar, the OctoMap
# file check, and the one number parser, file-kind dispatcher and requireFile every reader
# uses.
# No MRPT, no OpenCV (CONVENTIONS §1): the core libraries never see a file.
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
pm_add_library(io
  SOURCES
    src/error.cpp
    src/file_kind.cpp
    src/atomic_file.cpp
    src/progress.cpp
    src/compressed.cpp
    src/ini.cpp
    src/tum.cpp
    src/octomap_file.cpp
  PUBLIC_DEPS pm::common
  PRIVATE_DEPS ZLIB::ZLIB BZip2::BZip2)
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
