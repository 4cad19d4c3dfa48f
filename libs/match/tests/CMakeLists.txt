# pm::match: the analytic gradient against central differences, RPROP on pm::sim worlds.
pm_add_test(match_oracle_test SOURCES gradient_test.cpp DEPS pm::match pm::sim LABELS oracle)
pm_add_test(match_unit_test SOURCES rprop_test.cpp DEPS pm::match pm::sim LABELS unit)
