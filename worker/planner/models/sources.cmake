# Sources of worker/planner/models, added to stitchlab_planner.
target_sources(stitchlab_planner PRIVATE)
