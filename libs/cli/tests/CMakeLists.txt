# The command-line parser.
pm_add_test(cli_unit_test SOURCES command_line_test.cpp DEPS pm::cli LABELS unit)
