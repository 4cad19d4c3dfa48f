# Google Benchmark programs: built by default, never run by ctest (CONVENTIONS §6).
foreach(b core mapbuild compare scaling robot robvigil msl lidar3d decide)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${b}/CMakeLists.txt)
    add_subdirectory(${b})
  endif()
endforeach()
