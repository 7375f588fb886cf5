#pragma once

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "stitchlab/v1/dataset.pb.h"
#include "stitchlab/v1/job.pb.h"
#include "worker/planner/diffusion/sampler.h"
#include "worker/planner/models/model_factory.h"
#include "worker/planner/train/checkpoint.h"
#include "worker/planner/train/train_options.h"

// The bridge from the configs of proto/stitchlab/v1/config.proto (a zero field means the
// documented default) to the planner library's option structs, and back from a checkpoint to the
// network it holds. A checkpoint's model_config is the serialised v1::TrainSpec it was trained
// from, so a sample or analyze job needs nothing but the checkpoint to rebuild the model.
namespace stitchlab::worker {

planner::ModelOptions ModelOptionsFrom(const v1::ModelConfig& model,
                                       const v1::DiffusionConfig& diffusion);
planner::DiffusionOptions DiffusionOptionsFrom(const v1::DiffusionConfig& diffusion);
// `pin_goal`: plans reach their goal by inpainting (Maze-GC, Didactic, unless the network reads
// its goal, model.chi_unet.goal_condition, or is a chunk network), so the last goal_states plan
// states are fixed in training as well as the first.
planner::TrainOptions TrainOptionsFrom(const v1::TrainConfig& train, bool pin_goal);
planner::SamplerOptions SamplerOptionsFrom(const v1::SampleConfig& sample);

// The trajectories of a dataset as float32 tensors [length, state_dim], raw units.
std::vector<torch::Tensor> TrajectoryTensors(const v1::Dataset& dataset);

// A decoded checkpoint and its network, holding the EMA weights, in eval mode.
struct TrainedModel {
  planner::Checkpoint checkpoint;
  v1::TrainSpec spec;
  std::shared_ptr<planner::DenoiserImpl> model;
};
// DataLossError for corrupt bytes or a model_config that is not a TrainSpec.
absl::StatusOr<TrainedModel> LoadTrainedModel(std::string_view checkpoint_bytes);

}  // namespace stitchlab::worker
