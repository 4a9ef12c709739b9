# The server layer. emulator/: the protocol emulator (VAPIX, ONVIF) that serves a
# PtzCamera over real HTTP (library plantshadow_server_emulator). Files directly in
# this folder (REST API, web viewer) form plantshadow_server once they exist.
file(GLOB server_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER server_sources EXCLUDE REGEX "_test\\.cc$")
if(server_sources)
  plantshadow_library(server DEPS plantshadow_core PkgConfig::HTTPLIB)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/emulator/CMakeLists.txt)
  add_subdirectory(emulator)
endif()
