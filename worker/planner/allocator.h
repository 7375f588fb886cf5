#pragma once

namespace stitchlab::planner {

// Process-wide glibc malloc settings under which a train step's buffers are reused rather than
// faulted in anew: blocks up to 32 MiB kept in the arenas, freed memory never trimmed back to the
// OS. A step frees and allocates the same tens of MiB of activations each time; under glibc's
// defaults each thread of a data-parallel step (TrainOptions::data_parallel) returns its arena's
// freed pages, so every step page-faults its buffers again: the fast Eq-Net's half-batch shares
// then took longer than the whole batch on one thread (docs/fast-path.md, "The fast path").
// The arenas stay glibc's, one per thread up to its limit: with all threads on one arena the
// U-Nets' many small allocations, made by the OpenMP threads of every LibTorch op, wait on its
// lock, and two threads trained the demo U-Net at 0.7× one thread's rate. The price: the process
// keeps its peak heap. Call once at start-up, before other threads run; the worker and the bench
// do.
void UseTrainingAllocatorSettings();

}  // namespace stitchlab::planner
