pm_add_test(buildinfo_test SOURCES buildinfo_test.cpp DEPS pm::buildinfo LABELS unit)
