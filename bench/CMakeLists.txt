# stitchlab-bench: performance goals are checked here, not in timed unit tests.
add_executable(stitchlab-bench
  bench_main.cc
  dashboard_bench.cc
  planner_bench.cc
  op_profile.cc
  planner_cases.cc
  roofline.cc
  queue_bench.cc
  sim_bench.cc
)
target_link_libraries(stitchlab-bench PRIVATE stitchlab_server stitchlab_sim stitchlab_planner
  stitchlab_study stitchlab_sweep dnnl CLI11::CLI11 PkgConfig::HTTPLIB)
# The checkout: the study-scale models come from its docs/sweeps, the Python peer from bench/.
target_compile_definitions(stitchlab-bench PRIVATE STITCHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
