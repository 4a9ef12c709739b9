plantshadow_library(core
  SOURCES ascii.cc atomic_file.cc clock.cc decimal.cc error.cc json_reader.cc listen_address.cc log.cc output_folder.cc
          units.cc
  TESTS ascii_test.cc atomic_file_test.cc clock_test.cc decimal_test.cc error_test.cc json_reader_test.cc listen_address_test.cc
        log_test.cc
        output_folder_test.cc units_test.cc
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp
  PRIVATE Threads::Threads)
