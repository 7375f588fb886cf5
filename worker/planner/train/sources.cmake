# Sources of worker/planner/train, added to stitchlab_planner.
target_sources(stitchlab_planner PRIVATE
  train/normalizer.cc
  train/windows.cc
  train/checkpoint.cc
  train/trainer.cc
)
