#pragma once

#include <string>
#include <vector>

#include "metrics/confidence.h"
#include "report/sweep_run.h"

namespace stitchlab::report {

// The per-configuration summary of a sweep, one row per group: model, seeds, completion,
// novelty, novel and complete, unique novel-and-complete, success, equivariance error,
// locality_integral, final loss, parameters; each the mean over seeds ± the half-width of the
// 95 % Student-t interval ("-" where no trial has it). Shared by the Markdown report, the demo's
// table and the dashboard.
std::vector<std::string> SummaryHeaders();
std::vector<std::vector<std::string>> SummaryRows(const SweepRun& run);

// A mean with its interval as a table shows it: "41.0% ± 3.2" for a rate, "0.0213 ± 0.004"
// otherwise, the mean alone for one seed, "-" for none.
std::string Cell(const metrics::MeanInterval& v, bool rate);

}  // namespace stitchlab::report
