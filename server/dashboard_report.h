#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "report/figures.h"
#include "report/study_reader.h"
#include "server/dashboard_sessions.h"

namespace stitchlab::server {

// A sweep's report as the dashboard shows it: its configurations and figures, computed through
// report/ once per state of its finished jobs and kept until a job of it finishes. Thread-safe.
class SweepReports {
 public:
  struct Entry {
    int64_t sweep_id = 0;
    report::SweepRun run;
    std::vector<report::Figure> figures;               // outcomes, memorization, loss, data scaling
    std::map<std::string, std::string> group_figures;  // "I/rollouts.png", "I/receptive-field.png"
  };

  // `reader` must outlive this.
  explicit SweepReports(report::StudyReader* reader) : reader_(reader) {}

  // `finished` identifies the state of the sweep's finished jobs (succeeded, failed, cancelled
  // counts); an entry computed for another state is recomputed.
  absl::StatusOr<std::shared_ptr<const Entry>> Get(int64_t sweep_id, const std::string& name,
                                                   const std::string& finished);

 private:
  absl::StatusOr<std::shared_ptr<const Entry>> Compute(int64_t sweep_id, const std::string& name);

  report::StudyReader* reader_;
  absl::Mutex mu_;
  std::map<int64_t, std::pair<std::string, std::shared_ptr<const Entry>>> cache_
      ABSL_GUARDED_BY(mu_);
};

// The sweep page's section above the result table: the per-configuration summary (means ± 95 %
// intervals over seeds) with a compare form, and the figures.
std::string GroupsSection(const SweepReports::Entry& entry);

// Two or more configurations side by side: their parameters (those that differ marked), their
// summary, rollouts and receptive fields. `groups` are indices into entry.run.groups.
absl::StatusOr<std::string> ComparePage(const SweepReports::Entry& entry,
                                        const std::vector<int>& groups,
                                        const DashboardSession& session);

}  // namespace stitchlab::server
