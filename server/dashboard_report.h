#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "report/figures.h"
#include "report/study_reader.h"
#include "report/sweep_run.h"
#include "server/dashboard_sessions.h"

namespace stitchlab::server {

// A sweep's report as the dashboard shows it: its configurations and figures, computed through
// report/ from the sweep's result rows and jobs (server/dashboard_cache.h keeps it per state of
// the sweep's finished jobs).
struct SweepReport {
  int64_t sweep_id = 0;
  report::SweepRun run;
  std::vector<report::Figure> figures;               // outcomes, memorization, loss, data scaling
  std::map<std::string, std::string> group_figures;  // "I/rollouts.png", "I/receptive-field.png"
};

// Groups `rows` (the sweep's QueryResults rows) by configuration and draws its figures; metric
// series and rollout blobs come through `reader`.
absl::StatusOr<std::shared_ptr<const SweepReport>> ComputeSweepReport(
    report::StudyReader& reader, int64_t sweep_id, const std::string& name,
    const std::vector<v1::ResultRow>& rows, const v1::ListJobsResponse& jobs);

// The sweep page's section above the result table: the per-configuration summary (means ± 95 %
// intervals over seeds) with a compare form, and the figures.
std::string GroupsSection(const SweepReport& entry);

// Two or more configurations side by side: their parameters (those that differ marked), their
// summary, rollouts and receptive fields. `groups` are indices into entry.run.groups.
absl::StatusOr<std::string> ComparePage(const SweepReport& entry, const std::vector<int>& groups,
                                        const DashboardSession& session);

}  // namespace stitchlab::server
