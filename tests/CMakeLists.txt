# Three tiers (CONVENTIONS §5), one folder per library: synthetic unit tests, oracle
# tests, dataset regressions. Labels: unit, oracle, dataset.
foreach(dir core io mapbuild mrpt_io localize_tool localize global)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
