# The user's tool: sweep-file parsing (YAML → SweepSpec), tables, verbs, the demo launcher.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLIENT_CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(stitchlab_sweep
  sweep_draws.cc
  sweep_expand.cc
  sweep_file.cc
  sweep_params.cc
  sweep_stages.cc
  yaml_to_proto.cc
)
target_link_libraries(stitchlab_sweep PUBLIC stitchlab_proto yaml-cpp absl::status absl::statusor
  absl::strings)

# The result-table grammar (`results --filter`, ordering, number formatting), which the
# coordinator applies to QueryResults too.
add_library(stitchlab_results result_filter.cc table.cc)
target_link_libraries(stitchlab_results PUBLIC stitchlab_proto absl::status absl::statusor
  absl::strings absl::str_format)

# The demo sweep is a file users can read (docs/sweeps/demo.yaml), compiled into the binary.
set(DEMO_SWEEP ${PROJECT_SOURCE_DIR}/docs/sweeps/demo.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DEMO_SWEEP})
file(READ ${DEMO_SWEEP} DEMO_SWEEP_TEXT)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/demo_sweep.inc "R\"yaml(${DEMO_SWEEP_TEXT})yaml\"\n")

add_library(stitchlab_client
  charts.cc
  child_process.cc
  cli_context.cc
  dataset_commands.cc
  demo.cc
  job_commands.cc
  npz_writer.cc
  progress_log.cc
  progress_view.cc
  report.cc
  report_data.cc
  report_figures.cc
  sweep_commands.cc
)
target_include_directories(stitchlab_client PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
find_package(ZLIB REQUIRED)
target_link_libraries(stitchlab_client PUBLIC stitchlab_sweep stitchlab_results stitchlab_proto stitchlab_metrics gRPC::grpc++ ZLIB::ZLIB
  PkgConfig::CLIENT_CAIRO absl::time absl::str_format)

add_executable(stitchlab main.cc)
target_link_libraries(stitchlab PRIVATE stitchlab_client CLI11::CLI11)

add_subdirectory(python)
