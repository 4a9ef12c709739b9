plantshadow_library(flow
  SOURCES constant_speed_model.cc flow_analysis.cc flow_layout.cc flow_pipeline.cc flow_render.cc
          flow_report.cc flow_truth.cc motion_segmentation.cc move_fit.cc rtls_sample.cc rtls_trace.cc
          rtls_transform.cc trace_sim.cc
  TESTS flow_analysis_test.cc flow_layout_test.cc flow_render_test.cc flow_report_test.cc motion_segmentation_test.cc
        move_fit_test.cc rtls_sample_test.cc rtls_trace_test.cc rtls_transform_test.cc
  PUBLIC plantshadow_core plantshadow_geometry plantshadow_plant plantshadow_model
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::CAIRO Ceres::ceres)

# The shipped RTLS samples (scenarios/rtls/*.csv, rtls_sample.h) embedded into the
# library, so `plantshadow demo` needs no source tree.
file(GLOB plantshadow_rtls_sample_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/rtls/*.csv)
plantshadow_embed_files(TARGET plantshadow_flow OUTPUT embedded_rtls_samples.cc NAMESPACE plantshadow::internal
                        FUNCTION EmbeddedRtlsSamples KEY NAME FILES ${plantshadow_rtls_sample_files})
