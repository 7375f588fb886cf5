#pragma once

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

// Reading what `stitchlab-worker run` (worker/local_run.h) leaves in its output folder.
namespace stitchlab::testing {

// A file's bytes ("" when it cannot be read).
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// A result value from a stage's result.json ("key": value); NaN when absent.
inline double ResultValue(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\"");
  if (at == std::string::npos) return std::nan("");
  return std::stod(json.substr(json.find(':', at) + 1));
}

}  // namespace stitchlab::testing
