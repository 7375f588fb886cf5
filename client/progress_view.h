#pragma once

#include <string>

#include "stitchlab/v1/service.pb.h"

namespace stitchlab::client {

// One line of sweep progress: a bar of finished jobs, counts by state, the running jobs' step,
// loss and ETA, e.g.
//   [########------------] 8/20 done  1 failed  2 running  | 3f2a.. step 40/100 loss 0.0312 | ETA
//   1m05s
std::string ProgressLine(const v1::SweepStatus& status, int bar_width = 24);

// "1h02m", "3m05s", "12s"; "?" for unknown (0 or negative).
std::string FormatDuration(double seconds);

}  // namespace stitchlab::client
