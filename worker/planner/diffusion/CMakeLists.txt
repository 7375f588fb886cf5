# Sources of worker/planner/diffusion, added to stitchlab_planner (defined one folder up).
target_sources(stitchlab_planner PRIVATE
  schedule.cc
  diffusion.cc
  sampler.cc
  chunked.cc
)
