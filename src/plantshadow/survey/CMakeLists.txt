plantshadow_library(survey
  SOURCES adjusted_solver.cc joint_solver.cc mark_height.cc paper_solver.cc plan_svg.cc report.cc shadow_solver.cc
          solve.cc
  TESTS adjusted_solver_test.cc joint_solver_test.cc mark_height_test.cc paper_solver_test.cc plan_svg_test.cc
        report_test.cc shadow_solver_test.cc
        solve_test.cc
  PUBLIC plantshadow_core plantshadow_geometry plantshadow_plant plantshadow_model
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::CAIRO Ceres::ceres)
