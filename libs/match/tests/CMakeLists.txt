pm_add_test(match_far_origin_test SOURCES far_origin_test.cpp DEPS pm::match pm::sim
            LABELS unit)
