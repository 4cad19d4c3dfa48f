# The tests build their rawlogs and oracles with MRPT's own classes.
find_package(MRPT 2.5 REQUIRED COMPONENTS io serialization poses obs maps)

pm_add_test(mrpt_io_oracle_test SOURCES rawlog_synthetic_test.cpp
            DEPS pm::mrpt_io pm::io pm::sensors mrpt::io mrpt::serialization mrpt::obs
                 mrpt::maps
            LABELS oracle)
pm_add_test(mrpt_io_dataset_test SOURCES rawlog_demo_test.cpp
            DEPS pm::mrpt_io mrpt::obs
            LABELS dataset)
