# The study's outcome metrics (docs/spec.md §2): primitive sets, novelty and completion of
# rollouts against the training set, the memorization curve, and confidence intervals across
# seeds. Plain C++; the sample runner scores rollouts with it and the report aggregates with it.
add_library(stitchlab_metrics
  confidence.cc
  metrics.cc
  primitive_set.cc
)
target_link_libraries(stitchlab_metrics PUBLIC stitchlab_include_root absl::status
  absl::statusor absl::strings)
