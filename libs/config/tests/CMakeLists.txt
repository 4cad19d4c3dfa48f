# pm::config: the shipped configs load, each section lands in its stage's params, and
# bad values are ConfigErrors naming the line.
pm_add_test(config_unit_test SOURCES config_test.cpp DEPS pm::config pm::io LABELS unit)
