# ONVIF driver: SOAP 1.2 calls (pugixml), WS-UsernameToken (OpenSSL libcrypto), OnvifCamera.
# The HTTP client (libcurl, Digest, retries) is the VAPIX driver's (camera/vapix/http_client.h).
plantshadow_library(camera_onvif
  DEPS plantshadow_camera_vapix plantshadow_camera plantshadow_core pugixml::pugixml OpenSSL::Crypto
       opencv_core opencv_imgcodecs)
