# The diffusion-planning library: models, diffusion, training, sampling, analyses. Plain C++ on
# LibTorch (CPU); no gRPC or SQLite. The only folder that includes torch headers.

add_library(stitchlab_planner
  models/time_embedding.cc
)
# Each part lists its own sources.
include(models/sources.cmake)
include(diffusion/sources.cmake)
include(train/sources.cmake)
include(analysis/sources.cmake)
include(fast/sources.cmake)
target_link_libraries(stitchlab_planner PUBLIC stitchlab_include_root ${TORCH_LIBRARIES} absl::status absl::statusor
  absl::strings)
target_compile_options(stitchlab_planner PUBLIC -Wno-unused-parameter -Wno-sign-compare)
target_precompile_headers(stitchlab_planner PRIVATE torch.h)
