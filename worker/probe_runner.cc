#include "worker/probe_runner.h"

#include <chrono>
#include <random>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace stitchlab::worker {
namespace {

// Sleeps `seconds`, waking every 20 ms to check whether the job should stop.
bool SleepUnlessStopped(JobContext& context, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (context.ShouldStop()) return false;
    std::this_thread::sleep_for(std::min<std::chrono::duration<double>>(
        std::chrono::milliseconds(20), end - std::chrono::steady_clock::now()));
  }
  return !context.ShouldStop();
}

std::string SeededBytes(uint64_t seed, int size) {
  std::mt19937_64 rng(seed);
  std::string bytes(static_cast<size_t>(size), '\0');
  for (char& b : bytes) b = static_cast<char>(rng() & 0xff);
  return bytes;
}

}  // namespace

absl::StatusOr<JobOutcome> ProbeRunner::Run(JobContext& context) {
  const v1::Job& job = context.leased().job();
  const v1::ProbeConfig& probe = job.spec().probe().probe();
  if (probe.fail_permanently()) {
    return absl::InvalidArgumentError("probe: told to fail permanently (fail_permanently)");
  }
  if (job.attempt() <= probe.fail_attempts()) {
    return absl::UnavailableError(absl::StrCat("probe: told to fail attempt ", job.attempt(),
                                               " (fail_attempts ", probe.fail_attempts(), ")"));
  }
  if (probe.hang()) {
    while (SleepUnlessStopped(context, 1.0)) {
    }
    return absl::AbortedError("probe: hung until stopped");
  }
  const int steps = std::max(1, probe.steps());
  int64_t start = 0;
  if (!context.leased().resume_checkpoint().empty()) {
    STITCHLAB_ASSIGN_OR_RETURN(std::string checkpoint,
                               context.FetchBlob(context.leased().resume_checkpoint()));
    if (!absl::SimpleAtoi(checkpoint.substr(checkpoint.rfind(' ') + 1), &start)) {
      return absl::DataLossError("probe: checkpoint does not hold a step: " + checkpoint);
    }
  }
  const double per_step = probe.sleep_seconds() / steps;
  for (int64_t step = start; step < steps; ++step) {
    if (!SleepUnlessStopped(context, per_step)) return absl::AbortedError("probe: stopped");
    v1::Progress progress;
    progress.set_step(step + 1);
    progress.set_total_steps(steps);
    progress.set_loss(1.0 / static_cast<double>(step + 2));
    progress.set_eta_seconds(per_step * static_cast<double>(steps - step - 1));
    context.SetProgress(progress);
    v1::MetricPoint point;
    point.set_key("probe.loss");
    point.set_step(step + 1);
    point.set_value(progress.loss());
    STITCHLAB_RETURN_IF_ERROR(context.ReportMetrics({point}));
    STITCHLAB_RETURN_IF_ERROR(context.SaveCheckpoint(
        step + 1, absl::StrCat("probe ", job.id(), " seed ", probe.seed(), " step ", step + 1)));
  }
  JobOutcome outcome;
  const int bytes = probe.blob_bytes() > 0 ? probe.blob_bytes() : 64;
  STITCHLAB_ASSIGN_OR_RETURN(outcome.outputs["probe"],
                             context.PutBlob(SeededBytes(probe.seed(), bytes)));
  auto& values = *outcome.result.mutable_values();
  values["value"] = static_cast<double>(probe.seed() % 1000) / 1000.0;
  values["steps_run"] = static_cast<double>(steps - start);
  values["resumed_from"] = static_cast<double>(start);
  return outcome;
}

}  // namespace stitchlab::worker
