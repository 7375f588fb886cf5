#include "client/progress_log.h"

#include "absl/strings/str_cat.h"
#include "client/progress_view.h"
#include "proto/names.h"
#include "results/table.h"

namespace stitchlab::client {
namespace {

// What changes exactly when some job changes state.
std::string StateKey(const v1::SweepStatus& status) {
  const v1::SweepCounts& c = status.sweep().counts();
  std::string key = absl::StrCat(c.pending(), ",", c.ready(), ",", c.leased(), ",", c.succeeded(),
                                 ",", c.failed(), ",", c.cancelled(), ":");
  for (const v1::Job& job : status.active_jobs()) absl::StrAppend(&key, job.id(), ",");
  return key;
}

std::string JobLine(const v1::Job& job) {
  std::string line = absl::StrCat("  ", job.id().substr(0, 8), " ", KindName(job.kind()));
  const v1::Progress& p = job.progress();
  if (p.total_steps() > 0) absl::StrAppend(&line, " step ", p.step(), "/", p.total_steps());
  if (p.loss() != 0) absl::StrAppend(&line, " loss ", FormatNumber(p.loss()));
  if (p.eta_seconds() > 0) absl::StrAppend(&line, " ETA ", FormatDuration(p.eta_seconds()));
  return line + "\n";
}

}  // namespace

absl::StatusOr<ProgressMode> ParseProgressMode(const std::string& name, bool stdout_is_tty) {
  if (name == "auto") return stdout_is_tty ? ProgressMode::kTty : ProgressMode::kPlain;
  if (name == "tty") return ProgressMode::kTty;
  if (name == "plain") return ProgressMode::kPlain;
  if (name == "none") return ProgressMode::kNone;
  return absl::InvalidArgumentError(
      absl::StrCat("--progress: '", name, "' is not one of auto, tty, plain, none"));
}

std::string ProgressLog::Update(const v1::SweepStatus& status, absl::Time now) {
  switch (mode_) {
    case ProgressMode::kNone:
      return "";
    case ProgressMode::kTty:
      drawn_ = true;
      return absl::StrCat("\r\033[K", ProgressLine(status));
    case ProgressMode::kPlain:
      break;
  }
  std::string out;
  std::map<std::string, absl::Time> seen;
  const std::string state = StateKey(status);
  const bool changed = state != last_state_;
  if (changed) {
    absl::StrAppend(&out, ProgressLine(status), "\n");
    last_state_ = state;
  }
  for (const v1::Job& job : status.active_jobs()) {
    auto it = last_job_line_.find(job.id());
    if (it == last_job_line_.end()) {
      seen[job.id()] = now;  // its start is on the state line just written
    } else if (now - it->second >= job_interval_) {
      absl::StrAppend(&out, JobLine(job));
      seen[job.id()] = now;
    } else {
      seen[job.id()] = it->second;
    }
  }
  last_job_line_ = std::move(seen);
  return out;
}

std::string ProgressLog::Finish() const { return drawn_ ? "\n" : ""; }

}  // namespace stitchlab::client
