# The diffusion-planning library: models, diffusion, training, sampling, analyses. Plain C++ on
# LibTorch (CPU); no gRPC or SQLite. The only folder that includes torch headers.

# One library with one precompiled torch header; each part (a subfolder) adds its sources to it
# in its own CMakeLists.txt.
add_library(stitchlab_planner allocator.cc)
set_source_files_properties(allocator.cc TARGET_DIRECTORY stitchlab_planner PROPERTIES
  SKIP_PRECOMPILE_HEADERS ON)
add_subdirectory(models)
add_subdirectory(diffusion)
add_subdirectory(train)
add_subdirectory(analysis)
add_subdirectory(fast)
target_link_libraries(stitchlab_planner PUBLIC stitchlab_include_root ${TORCH_LIBRARIES}
  absl::status absl::statusor absl::strings)
target_compile_options(stitchlab_planner PUBLIC -Wno-unused-parameter -Wno-sign-compare)
target_precompile_headers(stitchlab_planner PRIVATE torch.h)
