# One library per concern, lowest layer first (PLANTSHADOW_LAYERS, set in the top CMakeLists.txt).
# A folder is added once it exists, so the tree builds at every step of its growth.

foreach(layer IN LISTS PLANTSHADOW_LAYERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
