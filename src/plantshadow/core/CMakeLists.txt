plantshadow_library(core DEPS Threads::Threads Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp)
