plantshadow_library(vision
  DEPS plantshadow_core plantshadow_geometry PkgConfig::APRILTAG Eigen3::Eigen
       opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
