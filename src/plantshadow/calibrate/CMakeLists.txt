# Calibration of a PTZ camera against reference tags: axes (backlash, repeatability,
# Eq. 23, pan offset, tilt-axis offset), zoom (focal length per zoom step) and the
# command-to-motion latency.
plantshadow_library(calibrate
  SOURCES axis_calibration.cc motion_latency.cc reference_layout.cc tag_sighting.cc zoom_calibration.cc
  TESTS axis_calibration_test.cc motion_latency_test.cc reference_layout_test.cc tag_sighting_test.cc zoom_calibration_test.cc
  PUBLIC plantshadow_core plantshadow_geometry plantshadow_plant plantshadow_vision plantshadow_camera
  TEST_DEPS plantshadow_camera_sim plantshadow_capture plantshadow_survey plantshadow_camera_emulator
            plantshadow_camera_vapix plantshadow_camera_onvif)
