# A sweep's report, whoever shows it: its trials grouped into configurations with means and
# 95 % intervals over seeds (sweep_run, summary) and its figures as PNG bytes (figures), read
# through a StudyReader: the CLI's over gRPC, the dashboard's from the coordinator's database.
add_library(stitchlab_report
  figures.cc
  summary.cc
  sweep_run.cc
  verdict.cc
)
target_link_libraries(stitchlab_report PUBLIC stitchlab_proto stitchlab_metrics stitchlab_render
  stitchlab_results stitchlab_common yaml-cpp absl::status absl::statusor absl::strings)
