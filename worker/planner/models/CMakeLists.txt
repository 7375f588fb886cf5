# Sources of worker/planner/models, added to stitchlab_planner (defined one folder up).
target_sources(stitchlab_planner PRIVATE layers.cc eqnet.cc unet.cc dit.cc model_factory.cc
  time_embedding.cc chi_unet.cc
  neighbour_conditioned.cc)
