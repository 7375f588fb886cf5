#include "worker/study/png_bytes.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"

namespace stitchlab::worker {

absl::StatusOr<std::string> PngBytes(const std::function<absl::Status(const std::string&)>& write) {
  static std::atomic<int> counter{0};
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      absl::StrCat("stitchlab-figure-", ::getpid(), "-", counter++, ".png");
  absl::Status written = write(path.string());
  std::string bytes;
  if (written.ok()) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream data;
    data << in.rdbuf();
    bytes = data.str();
  }
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  if (!written.ok()) return written;
  if (bytes.empty()) return absl::InternalError("the figure came out empty");
  return bytes;
}

}  // namespace stitchlab::worker
