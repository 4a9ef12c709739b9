plantshadow_library(vision
  DEPS plantshadow_core plantshadow_geometry plantshadow_plant PkgConfig::APRILTAG Eigen3::Eigen
       opencv_core opencv_imgproc opencv_imgcodecs Threads::Threads)
