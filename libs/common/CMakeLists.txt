# The vocabulary every stage shares: Pose2D, PointCloud, angle helpers (header-only).
pm_add_header_library(common DEPS Eigen3::Eigen)
