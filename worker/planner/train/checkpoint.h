#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "worker/planner/diffusion/diffusion.h"
#include "worker/planner/torch.h"
#include "worker/planner/train/normalizer.h"
#include "worker/planner/train/train_options.h"

namespace stitchlab::planner {

// Named tensors of a module, parameters first, then buffers, in the module's order.
using NamedTensors = std::vector<std::pair<std::string, torch::Tensor>>;

// Everything a training run needs to continue, or a sampler to run: a plain value.
struct Checkpoint {
  // The caller's recipe for rebuilding the network (e.g. a serialised ModelConfig proto); the
  // planner stores it and hands it back, never parses it.
  std::string model_config;
  DiffusionOptions diffusion;
  TrainOptions train;
  int64_t step = 0;  // optimiser steps taken.
  Normalizer normalizer;
  NamedTensors weights;         // the trained network's parameters and buffers.
  NamedTensors ema;             // the same names: EMA parameters (use these for sampling).
  std::string optimizer_state;  // AdamW state, as LibTorch archive bytes.
  torch::Tensor rng_state;      // the trainer's generator state (uint8).
};

// Serialises to one self-checking byte string: a header (magic, payload length, FNV-1a-64 of the
// payload) and a torch::serialize::OutputArchive. InternalError if LibTorch fails.
absl::StatusOr<std::string> EncodeCheckpoint(const Checkpoint& checkpoint);

// Parses EncodeCheckpoint's bytes. DataLossError (never a crash) for truncated, altered or
// foreign bytes, or an archive that lacks a field.
absl::StatusOr<Checkpoint> DecodeCheckpoint(std::string_view bytes);

// Deep copies of `module`'s parameters and buffers (recursively, by their dotted names).
NamedTensors ModuleState(const torch::nn::Module& module);

// Copies `state` into `module`'s parameters and buffers, which must match by name and shape
// exactly (InvalidArgumentError naming the first mismatch otherwise).
absl::Status LoadModuleState(const NamedTensors& state, torch::nn::Module& module);

}  // namespace stitchlab::planner
