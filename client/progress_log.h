#pragma once

#include <map>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "stitchlab/v1/service.pb.h"

namespace stitchlab::client {

// How sweep progress is shown (`--progress`): a live bar redrawn in place (tty), lines fit for
// a log file (plain), or nothing (none).
enum class ProgressMode { kTty, kPlain, kNone };

// "auto" (tty when stdout is a terminal, plain otherwise), "tty", "plain" or "none".
absl::StatusOr<ProgressMode> ParseProgressMode(const std::string& name, bool stdout_is_tty);

// Turns the stream of a sweep's statuses into what is written to stdout.
//   tty:   every update redraws one line ("\r\033[K" + ProgressLine).
//   plain: a ProgressLine whenever a job changes state (the counts by state or the set of
//          running jobs change), and for each running job at most one line per
//          `job_interval` with its step, loss and ETA; nothing in between.
//   none:  nothing.
// Not thread-safe; one per watched sweep.
class ProgressLog {
 public:
  explicit ProgressLog(ProgressMode mode, absl::Duration job_interval = absl::Seconds(30))
      : mode_(mode), job_interval_(job_interval) {}

  // The text to write for `status`, received at `now`; may be empty.
  std::string Update(const v1::SweepStatus& status, absl::Time now);
  // The text that ends the display ("\n" after a live line, else empty).
  std::string Finish() const;

 private:
  ProgressMode mode_;
  absl::Duration job_interval_;
  bool drawn_ = false;
  std::string last_state_;                           // counts by state and running job ids
  std::map<std::string, absl::Time> last_job_line_;  // running job id → its last line
};

}  // namespace stitchlab::client
