#include "worker/planner/allocator.h"

#include <malloc.h>

namespace stitchlab::planner {

void UseTrainingAllocatorSettings() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum; also stops its dynamic threshold
  mallopt(M_TRIM_THRESHOLD, -1);        // never trim (the argument is read as unsigned)
}

}  // namespace stitchlab::planner
