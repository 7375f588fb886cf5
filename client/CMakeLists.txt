# The user's tool: the verbs over gRPC, the Markdown report and its charts, dataset export,
# the demo launcher, and the Python client (python/).
# The demo sweep is a file users can read (docs/sweeps/demo.yaml), compiled into the binary.
set(DEMO_SWEEP ${PROJECT_SOURCE_DIR}/docs/sweeps/demo.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DEMO_SWEEP})
file(READ ${DEMO_SWEEP} DEMO_SWEEP_TEXT)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/demo_sweep.inc "R\"yaml(${DEMO_SWEEP_TEXT})yaml\"\n")

add_library(stitchlab_client
  cli_study_reader.cc
  child_process.cc
  cli_context.cc
  dataset_commands.cc
  demo.cc
  job_commands.cc
  npz_writer.cc
  progress_log.cc
  progress_view.cc
  report.cc
  sweep_commands.cc
)
target_include_directories(stitchlab_client PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
find_package(ZLIB REQUIRED)
target_link_libraries(stitchlab_client PUBLIC stitchlab_sweep stitchlab_report stitchlab_results stitchlab_rpc stitchlab_proto stitchlab_metrics
  stitchlab_common gRPC::grpc++ ZLIB::ZLIB
  stitchlab_render absl::time absl::str_format)

add_executable(stitchlab stitchlab_main.cc)
target_link_libraries(stitchlab PRIVATE stitchlab_client CLI11::CLI11)

add_subdirectory(python)
