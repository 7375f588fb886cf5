# Result tables: the `results --filter` grammar and ordering over ResultRows (the coordinator
# filters QueryResults with it), and tables rendered as aligned text, CSV or JSON with numbers
# written one way everywhere.
add_library(stitchlab_results
  result_filter.cc
  table.cc
)
target_link_libraries(stitchlab_results PUBLIC stitchlab_proto stitchlab_common absl::status
  absl::statusor absl::strings absl::str_format)
