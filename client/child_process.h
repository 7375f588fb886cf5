#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace stitchlab::client {

// A child process whose stdout and stderr go to a log file. The destructor kills (SIGKILL) and
// reaps a child still running, so no process outlives its owner by accident. Not thread-safe.
class ChildProcess {
 public:
  static absl::StatusOr<ChildProcess> Start(const std::vector<std::string>& argv,
                                            const std::string& log_path);
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ~ChildProcess();

  pid_t pid() const { return pid_; }
  const std::string& log_path() const { return log_path_; }

  void Signal(int signal) const;
  // Waits up to `timeout_ms` for the child to exit; returns its exit code (128 + signal when
  // killed by one), or nullopt on timeout.
  std::optional<int> Wait(int64_t timeout_ms);
  // Polls the log until a line contains `marker`; returns the rest of that line after it.
  absl::StatusOr<std::string> AwaitLogLine(const std::string& marker, int64_t timeout_ms) const;
  // SIGTERM, then SIGKILL if it has not exited within `grace_ms`.
  int Stop(int64_t grace_ms);

 private:
  ChildProcess(pid_t pid, std::string log_path) : pid_(pid), log_path_(std::move(log_path)) {}
  pid_t pid_ = -1;
  std::string log_path_;
};

// The directory holding the running executable.
std::string SelfDirectory();
// The first of `candidates` (paths relative to SelfDirectory(), then names on PATH) that exists.
absl::StatusOr<std::string> FindExecutable(const std::string& name,
                                           const std::vector<std::string>& relative_dirs);

}  // namespace stitchlab::client
