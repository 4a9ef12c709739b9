plantshadow_library(geometry DEPS plantshadow_core Eigen3::Eigen Ceres::ceres)
