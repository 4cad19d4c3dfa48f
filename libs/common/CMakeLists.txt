# The vocabulary every stage shares: Pose2D, compose/between/inverse, PointCloud, angle
# helpers. Header-only (Eigen).
add_library(pm_common INTERFACE)
add_library(pm::common ALIAS pm_common)
target_include_directories(pm_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pm_common INTERFACE Eigen3::Eigen)
target_compile_features(pm_common INTERFACE cxx_std_17)
