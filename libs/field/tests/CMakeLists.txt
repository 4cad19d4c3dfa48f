# pm::field: the EDT against brute force, the bilinear lookup and Sobel gradients.
pm_add_test(field_oracle_test SOURCES edt_test.cpp DEPS pm::field LABELS oracle)
pm_add_test(field_unit_test SOURCES field_test.cpp DEPS pm::field pm::sim LABELS unit)

pm_add_test(field_grid3d_test SOURCES grid3d_test.cpp DEPS pm::field LABELS oracle)
