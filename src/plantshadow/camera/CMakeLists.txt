# The camera layer, one folder per protocol:
#   this folder   plantshadow_camera: PtzCamera, zoom model, camera profile, URIs and
#                 the password, what every driver shares (positions, the at-rest
#                 loop, JPEG decoding)
#   http/         plantshadow_camera_http: libcurl with Digest, retries (VAPIX and ONVIF)
#   sim/ vapix/ onvif/   the drivers (plantshadow_camera_<driver>)
#   emulator/     plantshadow_camera_emulator: VAPIX and ONVIF served over HTTP from any
#                 PtzCamera, and the drivers' end-to-end tests
#   factory/      plantshadow_camera_factory: opens a camera from its URI (it links every
#                 driver, which link the base, so it is a layer of its own)
plantshadow_library(camera
  SOURCES camera_profile.cc camera_uri.cc jpeg_image.cc ptz_position.cc rest_wait.cc zoom_model.cc
  TESTS camera_profile_test.cc camera_uri_test.cc jpeg_image_test.cc ptz_position_test.cc rest_wait_test.cc
        zoom_model_test.cc
  PUBLIC plantshadow_core plantshadow_geometry plantshadow_vision opencv_core
  PRIVATE yaml-cpp opencv_imgcodecs
  TEST_DEPS plantshadow_plant)

foreach(part http sim vapix onvif factory emulator)
  add_subdirectory(${part})
endforeach()
