pm_add_test(msl_lut_tool_test SOURCES lut_tool_test.cpp DEPS pm::msl pm::io LABELS unit)
