# Sources of worker/planner/diffusion, added to stitchlab_planner.
target_sources(stitchlab_planner PRIVATE
  diffusion/schedule.cc
  diffusion/diffusion.cc
  diffusion/sampler.cc
)
