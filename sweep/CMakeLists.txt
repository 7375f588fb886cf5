# The sweep language: a YAML sweep file parsed, checked and expanded into a SweepSpec of trials
# and stages (docs/sweep-files.md; sweep_plan.h shows how its parts fit). The client submits
# what it produces, the coordinator expands text that clients without it send, and the worker
# runs one trial of a file locally (`stitchlab-worker run`).
add_library(stitchlab_sweep
  sweep_draws.cc
  sweep_expand.cc
  sweep_file.cc
  sweep_overrides.cc
  sweep_params.cc
  sweep_stages.cc
  yaml_to_proto.cc
)
target_link_libraries(stitchlab_sweep PUBLIC stitchlab_proto stitchlab_common yaml-cpp
  absl::status absl::statusor absl::strings)
