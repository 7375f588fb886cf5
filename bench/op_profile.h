#pragma once

#include <functional>
#include <string>
#include <vector>

namespace stitchlab::bench {

// Self time per LibTorch operator (autograd nodes included) over the calls `run` makes on this
// thread: each op's wall time minus that of the ops it called, so the rows add up to the time
// spent inside LibTorch's dispatcher; `other` is the rest (the caller's own code, such as the
// fast path's kernels, which dispatch nothing).
struct OpTime {
  std::string name;
  double seconds = 0;
  int calls = 0;
};
struct OpProfile {
  std::vector<OpTime> ops;  // by self time, largest first
  double total_seconds = 0, other_seconds = 0;
};
OpProfile ProfileOps(const std::function<void()>& run);

}  // namespace stitchlab::bench
