plantshadow_library(geometry
  SOURCES adjusted_resection.cc axis_correction.cc bearing.cc donner_resection.cc facility_pose.cc
          facility_uncertainty.cc flat_marker_yaw.cc helmert.cc p3p.cc planar_pose.cc plane_intersection.cc
          ranged_mark.cc rigid3.cc tag_yaw.cc umeyama.cc
  TESTS adjusted_resection_test.cc axis_correction_test.cc bearing_residual_test.cc bearing_test.cc donner_resection_test.cc
        facility_pose_test.cc facility_uncertainty_test.cc flat_marker_yaw_test.cc helmert_test.cc
        line_box_test.cc p3p_test.cc planar_pose_test.cc plane_intersection_test.cc ranged_mark_test.cc rigid3_test.cc
        robust_estimation_test.cc tag_yaw_test.cc umeyama_test.cc
  PUBLIC plantshadow_core Eigen3::Eigen
  PRIVATE Ceres::ceres)
