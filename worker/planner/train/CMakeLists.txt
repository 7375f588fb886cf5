# Sources of worker/planner/train, added to stitchlab_planner (defined one folder up).
target_sources(stitchlab_planner PRIVATE
  normalizer.cc
  windows.cc
  checkpoint.cc
  trainer.cc
  thread_team.cc
)
# The trainer sets its calling thread's OpenMP team size (omp_set_num_threads): the same libgomp
# that LibTorch runs on.
target_link_libraries(stitchlab_planner PRIVATE gomp)
