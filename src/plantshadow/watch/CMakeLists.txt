plantshadow_library(watch
  DEPS plantshadow_core plantshadow_plant plantshadow_camera plantshadow_camera_sim plantshadow_scan
       plantshadow_survey plantshadow_capture plantshadow_history)
