pm_add_test(track_odometry_check_test SOURCES odometry_check_test.cpp DEPS pm::track
            LABELS unit)
# The Tracker with faulty odometry in the simulator (the Tracker is in pm::localize until
# the library move of issue 14).
pm_add_test(track_odometry_fault_sim_test SOURCES odometry_fault_sim_test.cpp
            DEPS pm::localize pm::sim LABELS unit)
