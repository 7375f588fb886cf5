# The SQLite file: one connection, schema migrations, and one store per table group. Knows the
# proto messages it persists, nothing of gRPC.
add_library(stitchlab_storage
  database.cc
  statement.cc
  schema.cc
  job_store.cc
  sweep_store.cc
  blob_store.cc
  metric_store.cc
  result_store.cc
  worker_store.cc
  event_log.cc
)
target_link_libraries(stitchlab_storage PUBLIC stitchlab_proto stitchlab_common SQLite::SQLite3
  absl::synchronization absl::flat_hash_map)
