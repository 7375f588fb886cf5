# stitchlab-bench: performance goals are checked here, not in timed unit tests.
add_executable(stitchlab-bench
  main.cc
  planner_bench.cc
  queue_bench.cc
  sim_bench.cc
)
target_link_libraries(stitchlab-bench PRIVATE stitchlab_server stitchlab_sim stitchlab_planner
  CLI11::CLI11)
# Only planner_bench.cc includes torch (the planner library's precompiled header cannot be
# reused here: gRPC's flags define _REENTRANT).
find_package(Torch REQUIRED)
