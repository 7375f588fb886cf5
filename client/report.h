#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "client/cli_context.h"
#include "report/sweep_run.h"

namespace stitchlab::client {

struct ReportOptions {
  std::string sweep;    // id or name
  std::string out_dir;  // created if missing; report.md and the figures go here
};

// `stitchlab report`: reads a sweep's results, metric series and blobs from the coordinator and
// writes OUT/report.md: a results table per configuration (mean ± 95 % CI over seeds), the
// trial listing, and figures (outcome bars, memorization curves, loss curves, receptive-field
// heat maps, locality vs data size, rollouts drawn on the task). Returns what it read, so that
// the demo can print its own table from the same numbers.
absl::StatusOr<report::SweepRun> WriteReport(const CliContext& cli, const ReportOptions& options);

// The per-configuration summary table (model, seeds, completion, novelty, novel and complete,
// unique, success, equivariance error, locality, final loss, parameters) as text.
std::string SummaryTable(const report::SweepRun& run, const std::string& format);

int Report(const CliContext& cli, const std::string& sweep, const std::string& out_dir);

}  // namespace stitchlab::client
