#pragma once

#include <cstdint>
#include <memory>

#include "absl/status/statusor.h"
#include "worker/planner/models/chi_unet.h"
#include "worker/planner/models/denoiser.h"
#include "worker/planner/models/dit.h"
#include "worker/planner/models/eqnet.h"
#include "worker/planner/models/unet.h"

namespace stitchlab::planner {

enum class Architecture { kEqNet, kUNet, kDiT, kChiUNet };

// Which implementation computes the network. Both build the same module tree, parameters and
// initialisation, so checkpoints and seeds carry over; the reference is LibTorch modules
// composed op by op (the numerical oracle), the fast path hand-fused CPU code (fast/).
enum class Kernels {
  kFast,       // fast/ where it covers the architecture and options, else the reference.
  kReference,  // the LibTorch modules of models/.
};

// Which network to build and how. Only the chosen architecture's options are read. The two
// time-embedding fields apply to whichever is built: time_embedding_dim > 0 replaces the
// options struct's own E (0 keeps it: 64 for Eq-Net and U-Net, 128 for DiT, 256 for the Chi
// U-Net), and integer_time_embedding replaces its flag (the Chi U-Net has none: its positional
// embedding is CleanDiffuser's, and the flag is refused).
struct ModelOptions {
  Architecture architecture = Architecture::kEqNet;
  EqNetOptions eqnet;
  UNetOptions unet;
  DiTOptions dit;
  ChiUNetOptions chi_unet;
  int64_t time_embedding_dim = 0;
  bool integer_time_embedding = false;
  Kernels kernels = Kernels::kFast;
  // N > 0: CompDiffuser's chunk network (models/neighbour_conditioned.h): the architecture is
  // built for horizon + 2N states and reads the neighbours' N-state overlaps beside the chunk.
  int64_t neighbour_overlap = 0;
};

// Builds the denoiser for trajectories [batch, horizon, state_dim], initialised from LibTorch's
// global generator as it stands (for a model whose weights are loaded next). InvalidArgument,
// naming the architecture and field, when the options cannot build a network for this horizon
// (e.g. "unet: horizon 100 must be divisible by 8").
absl::StatusOr<std::shared_ptr<DenoiserImpl>> MakeDenoiser(const ModelOptions& options,
                                                           int64_t state_dim, int64_t horizon);
// The same, with the global generator seeded with `seed` first: weights that depend on the seed
// alone, even while other threads build models (both hold one process-wide lock).
absl::StatusOr<std::shared_ptr<DenoiserImpl>> MakeSeededDenoiser(const ModelOptions& options,
                                                                 int64_t state_dim, int64_t horizon,
                                                                 uint64_t seed);

// Whether options.kernels == kFast builds a fast-path network for these options (else it builds
// the reference).
bool HasFastPath(const ModelOptions& options, int64_t state_dim);

// Whether the trainer's data-parallel steps (TrainOptions::data_parallel) pay for this network:
// with kernels: fast, every architecture but an Eq-Net without a fast network. Measured with
// stitchlab-bench planner on 2 threads against the one-pass step (docs/fast-path.md, "The
// fast path"): LibTorch's many small ops barely use a second thread within one call, so two
// half-batch shares side by side beat one full-batch pass for every network here.
bool DataParallelPays(const ModelOptions& options, int64_t state_dim);

// The number of trainable parameter elements of a module.
int64_t CountParameters(const torch::nn::Module& module);

}  // namespace stitchlab::planner
