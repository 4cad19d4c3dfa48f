pm_add_test(test_edt SOURCES test_edt.cpp DEPS pm::field LABELS oracle)
pm_add_test(test_field SOURCES test_field.cpp DEPS pm::field pm::sim LABELS unit)
pm_add_test(test_match_gradient SOURCES test_match_gradient.cpp DEPS pm::match pm::sim
            LABELS oracle)
pm_add_test(test_rprop SOURCES test_rprop.cpp DEPS pm::match pm::sim LABELS unit)
pm_add_test(test_ceres_crosscheck SOURCES test_ceres_crosscheck.cpp
            DEPS pm::match pm::match_ceres pm::sim LABELS oracle)
pm_add_test(test_sensors SOURCES test_sensors.cpp DEPS pm::sensors LABELS unit)
pm_add_test(test_ekf SOURCES test_ekf.cpp DEPS pm::track LABELS unit)
pm_add_test(test_tracker SOURCES test_tracker.cpp DEPS pm::localize pm::sim LABELS unit)
