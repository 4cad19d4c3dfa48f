pm_add_test(field_grid3d_test SOURCES grid3d_test.cpp DEPS pm::field LABELS oracle)
