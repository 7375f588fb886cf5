#include "client/progress_view.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "results/table.h"

namespace stitchlab::client {

std::string FormatDuration(double seconds) {
  if (!(seconds > 0)) return "?";
  const int64_t s = static_cast<int64_t>(std::llround(seconds));
  if (s >= 3600) return absl::StrFormat("%dh%02dm", s / 3600, (s % 3600) / 60);
  if (s >= 60) return absl::StrFormat("%dm%02ds", s / 60, s % 60);
  return absl::StrFormat("%ds", s);
}

std::string ProgressLine(const v1::SweepStatus& status, int bar_width) {
  const v1::SweepCounts& c = status.sweep().counts();
  const int finished = c.succeeded() + c.failed() + c.cancelled();
  const int filled = c.total() > 0 ? bar_width * finished / c.total() : 0;
  std::string line =
      absl::StrCat("[", std::string(filled, '#'), std::string(bar_width - filled, '-'), "] ",
                   c.succeeded(), "/", c.total(), " done");
  if (c.failed() > 0) absl::StrAppend(&line, "  ", c.failed(), " failed");
  if (c.cancelled() > 0) absl::StrAppend(&line, "  ", c.cancelled(), " cancelled");
  absl::StrAppend(&line, "  ", c.leased(), " running  ", c.ready() + c.pending(), " waiting");
  for (int i = 0; i < status.active_jobs_size() && i < 2; ++i) {
    const v1::Job& job = status.active_jobs(i);
    absl::StrAppend(&line, "  | ", job.id().substr(0, 8));
    if (job.progress().total_steps() > 0) {
      absl::StrAppend(&line, " step ", job.progress().step(), "/", job.progress().total_steps());
    }
    if (job.progress().loss() != 0) {
      absl::StrAppend(&line, " loss ", FormatNumber(job.progress().loss()));
    }
  }
  if (!status.sweep().done())
    absl::StrAppend(&line, "  | ETA ", FormatDuration(status.eta_seconds()));
  return line;
}

}  // namespace stitchlab::client
