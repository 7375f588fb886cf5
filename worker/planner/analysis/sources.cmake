# Sources of worker/planner/analysis, added to stitchlab_planner.
target_sources(stitchlab_planner PRIVATE analysis/flop_count.cc analysis/heatmap_png.cc
  analysis/receptive_field.cc)
target_link_libraries(stitchlab_planner PUBLIC stitchlab_render)
# Plain Cairo: no torch headers, so no precompiled header either.
set_source_files_properties(analysis/heatmap_png.cc PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
