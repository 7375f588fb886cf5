#pragma once

// The planner library's one way into LibTorch. Every planner source includes this header, and
// the library precompiles it (CMake target_precompile_headers), so the heavy torch headers are
// parsed once per build instead of once per translation unit.
#include <torch/torch.h>
