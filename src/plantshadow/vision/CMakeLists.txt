plantshadow_library(vision
  SOURCES apriltag_detector.cc camera_response.cc edge_refinement.cc image_check.cc synthetic_tag.cc tag_family.cc
          tag_geometry.cc tag_image.cc
  TESTS apriltag_detector_test.cc camera_response_test.cc image_check_test.cc synthetic_tag_test.cc tag_geometry_test.cc
        tag_image_test.cc
  PUBLIC plantshadow_core plantshadow_plant Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE plantshadow_geometry PkgConfig::APRILTAG Threads::Threads)
