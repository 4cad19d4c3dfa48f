pm_add_test(vision_lut_test SOURCES lut_test.cpp DEPS pm::vision LABELS oracle)
pm_add_test(vision_mirror_test SOURCES mirror_test.cpp DEPS pm::vision LABELS unit)
pm_add_test(vision_scan_test SOURCES scan_test.cpp DEPS pm::vision LABELS unit)
pm_add_test(vision_params_test SOURCES params_test.cpp DEPS pm::vision LABELS unit)
# The real Falcons frames against the field map (mapbuild) with Perfect Match and the
# global localiser: the MSL pipeline downstream of the vision, on real line points.
find_package(nlohmann_json 3 REQUIRED)
pm_add_test(vision_falcons_dataset_test SOURCES falcons_dataset_test.cpp
            DEPS pm::mapbuild pm::match pm::global nlohmann_json::nlohmann_json LABELS dataset)
