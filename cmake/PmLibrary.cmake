# One helper for every library and test (CONVENTIONS §7).

set(PM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

# pm_add_library(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates target pm_<name> with alias pm::<name>; public headers under include/.
function(pm_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(pm_${name} ${ARG_SOURCES})
  add_library(pm::${name} ALIAS pm_${name})
  target_include_directories(pm_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(pm_${name} PRIVATE ${PM_WARNINGS})
  target_link_libraries(pm_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(pm_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# pm_add_test(<name> SOURCES ... DEPS ... [LABELS ...] [TIMEOUT s])
# One GoogleTest executable, registered with ctest by gtest_discover_tests.
function(pm_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${PM_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_compile_definitions(${name} PRIVATE
    PM_SHARED_DATASETS="${PM_SHARED_DATASETS}"
    PM_MRPT_DATASETS="${PM_MRPT_DATASETS}"
    PM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(PM_SANITIZE)
    # Sanitized code runs 2-4x slower (the Radish fault runs took over 300 s under ASan).
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * 4")
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
                       DISCOVERY_TIMEOUT 60)
endfunction()

# pm_add_benchmark(<name> SOURCES ... DEPS ...)
function(pm_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${PM_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    PM_SHARED_DATASETS="${PM_SHARED_DATASETS}"
    PM_MRPT_DATASETS="${PM_MRPT_DATASETS}"
    PM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
