# The tests build their rawlogs and oracles with MRPT's own classes.
find_package(MRPT 2.5 REQUIRED COMPONENTS io serialization poses obs maps)
set(PM_MRPT_DATASETS "/usr/share/mrpt/datasets"
    CACHE PATH "MRPT's sample datasets (Debian package mrpt-common)")

pm_add_test(test_mrpt_io_synthetic SOURCES test_rawlog_synthetic.cpp
            DEPS pm::mrpt_io pm::io pm::sensors mrpt::io mrpt::serialization mrpt::obs
                 mrpt::maps
            LABELS oracle)
pm_add_test(test_mrpt_io_demo SOURCES test_rawlog_demo.cpp
            DEPS pm::mrpt_io mrpt::obs
            LABELS dataset)
target_compile_definitions(test_mrpt_io_demo PRIVATE PM_MRPT_DATASETS="${PM_MRPT_DATASETS}")
