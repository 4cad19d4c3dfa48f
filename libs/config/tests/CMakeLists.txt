pm_add_test(config_path_test SOURCES config_path_test.cpp DEPS pm::config LABELS unit)
