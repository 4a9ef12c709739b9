# The camera layer's base: zoom -> intrinsics, camera profiles, camera URIs.
# Drivers in subfolders are libraries of their own (plantshadow_camera_<driver>).
plantshadow_library(camera
  DEPS plantshadow_core plantshadow_geometry plantshadow_vision yaml-cpp opencv_core)

foreach(driver sim vapix onvif)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${driver}/CMakeLists.txt)
    add_subdirectory(${driver})
  endif()
endforeach()
