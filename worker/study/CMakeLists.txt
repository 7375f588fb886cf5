# The study's job runners on LibTorch (train, sample, analyze) and the default runner registry.
# Their sources include torch through the planner's headers; they get the planner's precompiled
# torch header of their own, since this target's flags differ from the planner's.
add_library(stitchlab_study
  analyze_runner.cc
  chunk_overlaps.cc
  default_registry.cc
  closed_loop.cc
  parent_checkpoint.cc
  planner_config.cc
  sample_runner.cc
  train_runner.cc
)
target_link_libraries(stitchlab_study PUBLIC stitchlab_worker stitchlab_planner stitchlab_metrics)
target_precompile_headers(stitchlab_study PRIVATE ${PROJECT_SOURCE_DIR}/worker/planner/torch.h)
