# Sources of worker/planner/models, added to stitchlab_planner.
target_sources(stitchlab_planner PRIVATE models/layers.cc models/eqnet.cc models/unet.cc
  models/dit.cc models/model_factory.cc)
