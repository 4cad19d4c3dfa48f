pm_add_test(sim_msl_localize_test SOURCES msl_localize_test.cpp
            DEPS pm::sim_msl pm::msl pm::localize pm::mapbuild LABELS unit TIMEOUT 600)
find_package(MRPT 2.5 REQUIRED COMPONENTS io serialization obs img)
pm_add_test(sim_msl_tool_test SOURCES tool_test.cpp
            DEPS pm::sim_msl pm::io mrpt::io mrpt::serialization mrpt::obs mrpt::img LABELS unit)
