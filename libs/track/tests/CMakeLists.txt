# pm::track: the EKF algebra, and the tracker on pm::sim worlds.
pm_add_test(track_unit_test SOURCES ekf_test.cpp tracker_test.cpp DEPS pm::track pm::sim
            LABELS unit)
