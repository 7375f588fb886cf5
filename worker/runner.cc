#include "worker/runner.h"

namespace stitchlab::worker {

bool IsRetryable(const absl::Status& status) {
  switch (status.code()) {
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kUnimplemented:
    case absl::StatusCode::kOutOfRange:
    case absl::StatusCode::kFailedPrecondition:
      return false;
    default:
      return true;
  }
}

void RunnerRegistry::Register(v1::JobKind kind, std::unique_ptr<Runner> runner) {
  runners_[kind] = std::move(runner);
}

Runner* RunnerRegistry::Find(v1::JobKind kind) const {
  auto it = runners_.find(kind);
  return it == runners_.end() ? nullptr : it->second.get();
}

std::vector<v1::JobKind> RunnerRegistry::kinds() const {
  std::vector<v1::JobKind> kinds;
  for (const auto& [kind, runner] : runners_) kinds.push_back(kind);
  return kinds;
}

}  // namespace stitchlab::worker
