# Protocol emulator: VAPIX and ONVIF over cpp-httplib, serving any PtzCamera (the virtual camera).
# It speaks ONVIF with the driver's SOAP helpers and WS-Security digest (camera_onvif).
# Its tests drive the real drivers (camera_vapix, camera_onvif) against it on loopback, and a
# whole capture through them (capture_through_emulator_test.cc, hence plantshadow_capture).
plantshadow_library(camera_emulator
  SOURCES camera_emulator.cc digest_auth.cc onvif_replies.cc personality.cc
  TESTS camera_emulator_test.cc capture_through_emulator_test.cc digest_auth_test.cc onvif_replies_test.cc
  PUBLIC plantshadow_camera plantshadow_core
  PRIVATE plantshadow_camera_onvif plantshadow_camera_http PkgConfig::HTTPLIB OpenSSL::Crypto pugixml::pugixml opencv_core
          opencv_imgcodecs Threads::Threads
  TEST_DEPS plantshadow_camera_vapix plantshadow_camera_sim plantshadow_camera_factory plantshadow_plant
            plantshadow_vision plantshadow_capture plantshadow_calibrate CURL::libcurl)
