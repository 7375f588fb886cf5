# Sources of worker/planner/analysis, added to stitchlab_planner (defined one folder up).
target_sources(stitchlab_planner PRIVATE flop_count.cc heatmap_png.cc
  receptive_field.cc)
target_link_libraries(stitchlab_planner PUBLIC stitchlab_render)
# Plain Cairo: no torch headers, so no precompiled header either.
set_source_files_properties(heatmap_png.cc TARGET_DIRECTORY stitchlab_planner PROPERTIES
  SKIP_PRECOMPILE_HEADERS ON)
