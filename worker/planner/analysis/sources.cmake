# Sources of worker/planner/analysis, added to stitchlab_planner.
target_sources(stitchlab_planner PRIVATE)
