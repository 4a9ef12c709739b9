plantshadow_library(flow DEPS plantshadow_core plantshadow_geometry plantshadow_plant plantshadow_survey
                    nlohmann_json::nlohmann_json PkgConfig::CAIRO)
