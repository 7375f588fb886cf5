# stitchlab-bench: performance goals are checked here, not in timed unit tests.
add_executable(stitchlab-bench
  main.cc
  queue_bench.cc
  sim_bench.cc
)
target_link_libraries(stitchlab-bench PRIVATE stitchlab_server stitchlab_sim CLI11::CLI11)
