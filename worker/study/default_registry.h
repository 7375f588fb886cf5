#pragma once

#include <memory>

#include "worker/runner.h"

namespace stitchlab::worker {

// The registry with every runner this build has: probe, collect, train, sample, analyze.
std::unique_ptr<RunnerRegistry> DefaultRegistry();

}  // namespace stitchlab::worker
