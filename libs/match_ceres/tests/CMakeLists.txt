# RPROP against Ceres on the same cost.
pm_add_test(match_ceres_oracle_test SOURCES crosscheck_test.cpp
            DEPS pm::match pm::match_ceres pm::sim LABELS oracle)
