#pragma once

#include <ATen/record_function.h>

// Names a fast-path kernel for LibTorch's RecordFunction callbacks, so that a profile of a train
// step (`stitchlab-bench planner --profile`) splits the fast path's time by kernel instead of
// showing it as time outside LibTorch's ops. Costs one flag test when nothing is recording.
#define STITCHLAB_PROFILE_SCOPE(name) RECORD_USER_SCOPE(name)
