# One helper for every library, app and test (CONVENTIONS §7).

set(PM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

include(GNUInstallDirs)

# pm_add_library(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates target pm_<name> with alias pm::<name>; public headers under include/. The
# library, its headers and its target (exported as pm::<name>) are installed
# (cmake/PmInstall.cmake).
function(pm_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(pm_${name} ${ARG_SOURCES})
  add_library(pm::${name} ALIAS pm_${name})
  target_include_directories(pm_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(pm_${name} PRIVATE ${PM_WARNINGS})
  target_link_libraries(pm_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(pm_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
  if(PM_SANITIZE)
    # A sanitized static library needs the sanitizer wherever it is used: its runtime at
    # link time, and the same compile flag in the code that includes its headers (Eigen's
    # allocator depends on __SANITIZE_ADDRESS__: a consumer compiled without it frees
    # with free() what the library allocated with Eigen's own aligned allocator). The
    # installed targets carry both, so a consumer of a sanitized install builds and runs
    # (inside this build, PmSanitize.cmake already sets them for every target).
    target_compile_options(pm_${name} INTERFACE
                           $<INSTALL_INTERFACE:-fsanitize=${PM_SANITIZE} -fno-omit-frame-pointer>)
    target_link_options(pm_${name} INTERFACE $<INSTALL_INTERFACE:-fsanitize=${PM_SANITIZE}>)
  endif()
  pm_install_library(pm_${name} ${CMAKE_CURRENT_SOURCE_DIR}/include)
endfunction()

# pm_add_header_library(<name> [DEPS ...]): an INTERFACE library of headers only.
function(pm_add_header_library name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_library(pm_${name} INTERFACE)
  add_library(pm::${name} ALIAS pm_${name})
  target_include_directories(pm_${name} INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(pm_${name} INTERFACE ${ARG_DEPS})
  target_compile_features(pm_${name} INTERFACE cxx_std_17)
  set_target_properties(pm_${name} PROPERTIES EXPORT_NAME ${name})
  pm_install_library(pm_${name} ${CMAKE_CURRENT_SOURCE_DIR}/include)
endfunction()

# The library target joins the exported set; its public headers (include/pm/...) go to
# the installed include folder. Private headers stay in src/ and are never installed.
function(pm_install_library target include_dir)
  install(TARGETS ${target} EXPORT pm_localizeTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
  if(EXISTS ${include_dir})
    install(DIRECTORY ${include_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
  endif()
endfunction()

# pm_add_app(<name> SOURCES ... DEPS ...): a command-line tool, installed into bin/.
function(pm_add_app name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${PM_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
endfunction()

# pm_add_test(<name> SOURCES ... DEPS ... [LABELS ...] [TIMEOUT s] [FIXTURES ...])
# One GoogleTest executable, registered with ctest by gtest_discover_tests; FIXTURES are
# ctest fixtures its tests require (made by a FIXTURES_SETUP test, e.g. generated inputs).
function(pm_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;RESOURCE_LOCK" "SOURCES;DEPS;LABELS;FIXTURES" ${ARGN})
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
  gtest_discover_tests(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} DISCOVERY_TIMEOUT 60)
  # Labels and fixtures are set by a script ctest reads after the discovered tests: given
  # in gtest_discover_tests' PROPERTIES, a list is split on its way through the generated
  # script and only its first element holds (the rest become property names).
  set(props "LABELS \"${ARG_LABELS}\"")
  if(ARG_FIXTURES)
    string(APPEND props " FIXTURES_REQUIRED \"${ARG_FIXTURES}\"")
  endif()
  # A machine-wide resource the executable's tests hold alone (a fixed UDP port).
  if(ARG_RESOURCE_LOCK)
    string(APPEND props " RESOURCE_LOCK \"${ARG_RESOURCE_LOCK}\"")
  endif()
  set(script "${CMAKE_CURRENT_BINARY_DIR}/${name}_properties.cmake")
  file(WRITE "${script}" "foreach(t IN LISTS ${name}_TESTS)\n"
                         "  set_tests_properties(\"\${t}\" PROPERTIES ${props})\n"
                         "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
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
