# The tests build their rawlogs and oracles with MRPT's own classes.
find_package(MRPT 2.5 REQUIRED COMPONENTS io serialization poses obs maps)

pm_add_test(test_mrpt_io_synthetic SOURCES test_rawlog_synthetic.cpp
            DEPS pm::mrpt_io pm::io pm::sensors mrpt::io mrpt::serialization mrpt::obs
                 mrpt::maps
            LABELS oracle)
pm_add_test(test_mrpt_io_demo SOURCES test_rawlog_demo.cpp
            DEPS pm::mrpt_io mrpt::obs
            LABELS dataset)
