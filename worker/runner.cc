#include "worker/runner.h"

#include "worker/collect_runner.h"
#include "worker/probe_runner.h"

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

std::unique_ptr<RunnerRegistry> DefaultRegistry() {
  auto registry = std::make_unique<RunnerRegistry>();
  registry->Register(v1::JOB_KIND_PROBE, std::make_unique<ProbeRunner>());
  registry->Register(v1::JOB_KIND_COLLECT, std::make_unique<CollectRunner>());
  return registry;
}

}  // namespace stitchlab::worker
