#pragma once

#include <cstdint>

namespace stitchlab::planner {

// How a denoiser is trained (docs/spec.md §4 "Training"; proto TrainConfig). Stored in checkpoints.
struct TrainOptions {
  int64_t steps = 1000;         // optimiser steps; the cosine learning-rate decay spans them.
  int64_t batch_size = 256;     // 256 navigation, 64 manipulation in the paper.
  double learning_rate = 2e-4;  // AdamW, decayed as lr · (1 + cos(π step / steps)) / 2.
  // Linear warm-up: step s < warmup_steps uses lr · (s + 1) / warmup_steps, and the cosine decay
  // spans the steps after it. 0 = none.
  int64_t warmup_steps = 0;
  double weight_decay = 1e-5;  // AdamW's decoupled weight decay.
  double grad_clip = 0;        // maximum global gradient norm; 0 = no clipping.
  double ema_rate = 0.999;     // ema ← rate · ema + (1 − rate) · weights, after every step.
  int64_t horizon = 64;        // plan length after down-sampling.
  int64_t skip = 8;            // down-sampling factor ("skip planning"); 1 = full rate.
  bool shift_augmentation =
      false;              // "U-Net + Aug" (docs/spec.md §3): shift each window by U{1..H}.
  bool normalize = true;  // min-max to [-1, 1]; false = identity (the released runs).
  // Inpainted in training (docs/spec.md §4): the first / last states of every window are given
  // clean to the network and excluded from the loss. 0 = none.
  int64_t fixed_first_states = 0;
  int64_t fixed_last_states = 0;
  uint64_t seed = 0;  // seeds the trainer's generator (data, times, noise).
  // Chunk networks (DenoiserImpl::neighbour_overlap): the fraction of windows whose neighbour
  // conditions are their endpoint states repeated (NeighbourConditions in
  // planner/diffusion/diffusion.h). 0 = their own first and last N states.
  double endpoint_conditions = 0;
  // ... and those endpoints also given clean and left out of the loss (EndpointConditions).
  bool inpaint_endpoint_conditions = false;
  // The fraction of training windows drawn to begin where a demonstration begins
  // (WindowDataset::Sample). 0: uniform windows.
  double start_windows = 0;
  // BF16 compute for the forward pass (planner/precision.h); weights, gradients, optimiser state
  // and the loss stay float32. A compute choice taken from the job, not stored in checkpoints.
  bool bf16 = false;
  // With torch::get_num_threads() = T > 1: each step's batch is split into T shares whose
  // forward and backward run side by side, one per thread of one intra-op thread each (a
  // ThreadTeam), and the shares' gradients are summed in share order. The same draws and the
  // same loss as one pass over the batch, to float summation order; runs stay bit-identical for
  // a given seed and T. The network's forward must allow concurrent calls (DenoiserImpl). Pays
  // where the network's ops scale worse over threads than over batch shares; the fast path's
  // choice. A compute choice taken from the job, not stored in checkpoints.
  bool data_parallel = false;
  // AdamW and the EMA as one pass over each parameter (fast/fused_update.h) instead of about a
  // dozen LibTorch ops, into the same optimiser state (checkpoints are alike). Equal to float
  // rounding. The fast path's choice; not stored.
  bool fused_update = false;
};

}  // namespace stitchlab::planner
