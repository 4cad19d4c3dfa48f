# One 3D lidar step (docs/lidar3d.md): band, deskew, selection and the match of one
# simulated VLP-16 sweep in geb079, with configs/lidar3d.ini's stage and tracker match.
pm_add_benchmark(bench_lidar3d SOURCES lidar3d_bench.cpp
                 DEPS pm::sensors pm::match pm::mapbuild pm::mapfile pm::mrpt_io pm::sim_robvigil pm::io pm::config)
