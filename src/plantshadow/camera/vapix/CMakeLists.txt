# Axis VAPIX driver: libcurl HTTP client (Digest, retries), MJPEG parser and reader, VapixCamera.
plantshadow_library(camera_vapix
  DEPS plantshadow_camera plantshadow_core CURL::libcurl opencv_core opencv_imgcodecs Threads::Threads)
