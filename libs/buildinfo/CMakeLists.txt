# What a tool was built from: project version, git commit, and the versions of MRPT,
# OpenCV, OctoMap and Ceres it was compiled against (every tool's --version).
# The commit is re-read at every build (not only at configure time) by a small script,
# which rewrites the generated file only when the commit changes.
set(PM_BUILDINFO_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/commit.cpp)
add_custom_target(pm_buildinfo_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${PM_BUILDINFO_COMMIT_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/write_commit.cmake
  BYPRODUCTS ${PM_BUILDINFO_COMMIT_CPP}
  COMMENT "Reading the git commit for --version" VERBATIM)
pm_add_library(buildinfo
  SOURCES src/buildinfo.cpp ${PM_BUILDINFO_COMMIT_CPP}
  PRIVATE_DEPS Ceres::ceres mrpt::core opencv_core)
add_dependencies(pm_buildinfo pm_buildinfo_commit)
target_compile_definitions(pm_buildinfo PRIVATE
  PM_PROJECT_VERSION="${PROJECT_VERSION}" PM_OCTOMAP_VERSION="${OCTOMAP_VERSION}")
if(PM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
