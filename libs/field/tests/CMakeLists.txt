# pm::field: the EDT against brute force (2D and 3D), the 3D field's lookup and gradients
# against the exact distance, the bilinear lookup and Sobel gradients, the sparse
# quantised blocks against the dense cells, the occupancy's states as a view or a vector.
pm_add_test(field_oracle_test SOURCES edt_test.cpp grid3d_test.cpp DEPS pm::field LABELS oracle)
pm_add_test(field_unit_test SOURCES field_test.cpp blocks_test.cpp cell_states_test.cpp DEPS pm::field pm::sim LABELS unit)
# CONVENTIONS §14: the 3D field at zero and at UTM scale gives the same lookups and
# matches, for a 3D cloud and for the tilting laser's points.
pm_add_test(field_far_origin_test SOURCES far_origin_test.cpp
            DEPS pm::field pm::match pm::sim pm::sensors LABELS unit)
