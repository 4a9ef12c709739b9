# The virtual PTZ camera: scene, renderer, mechanics and the PtzCamera driver on a virtual clock.
plantshadow_library(camera_sim DEPS plantshadow_camera plantshadow_plant plantshadow_vision plantshadow_geometry
                    plantshadow_core opencv_core opencv_imgproc opencv_imgcodecs)
