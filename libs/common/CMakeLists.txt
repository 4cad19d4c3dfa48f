# The vocabulary every stage shares: Pose2D, compose/between/inverse, PointCloud, angle
# helpers. Header-only (Eigen).
pm_add_header_library(common DEPS Eigen3::Eigen)
