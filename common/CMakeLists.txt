# Small pieces every other folder uses: the injectable clock, SHA-256, status macros, log format.
add_library(stitchlab_common
  clock.cc
  json_escape.cc
  logging.cc
  sha256.cc
)
target_link_libraries(stitchlab_common PUBLIC stitchlab_include_root absl::status absl::statusor absl::strings
  absl::time absl::synchronization absl::str_format OpenSSL::Crypto PRIVATE spdlog::spdlog)
