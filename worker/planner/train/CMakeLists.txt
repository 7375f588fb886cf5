# Sources of worker/planner/train, added to stitchlab_planner (defined one folder up).
target_sources(stitchlab_planner PRIVATE
  normalizer.cc
  windows.cc
  checkpoint.cc
  trainer.cc
  thread_team.cc
)
