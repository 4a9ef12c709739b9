# The camera drivers' HTTP: libcurl with our own RFC 7616 Digest (OpenSSL EVP), timeouts, retries
# (VAPIX and ONVIF share it).
plantshadow_library(camera_http
  SOURCES http_client.cc http_digest.cc
  TESTS http_client_test.cc http_digest_test.cc
  PUBLIC plantshadow_camera plantshadow_core
  PRIVATE CURL::libcurl OpenSSL::Crypto
  TEST_DEPS PkgConfig::HTTPLIB Threads::Threads)
