#include "worker/study/planner_config.h"

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace stitchlab::worker {
namespace {

template <typename T>
T Or(T value, T fallback) {
  return value != T{} ? value : fallback;
}

planner::Padding PaddingFrom(v1::Padding padding) {
  switch (padding) {
    case v1::PADDING_CIRCULAR:
      return planner::Padding::kCircular;
    case v1::PADDING_ZEROS:
      return planner::Padding::kZeros;
    default:
      return planner::Padding::kReplicate;
  }
}

planner::PositionalEncoding EncodingFrom(v1::PositionalEncoding encoding) {
  switch (encoding) {
    case v1::POSITIONAL_ENCODING_RELEASED:
      return planner::PositionalEncoding::kReleased;
    case v1::POSITIONAL_ENCODING_STANDARD:
      return planner::PositionalEncoding::kStandard;
    default:
      return planner::PositionalEncoding::kNone;
  }
}

}  // namespace

planner::ModelOptions ModelOptionsFrom(const v1::ModelConfig& model,
                                       const v1::DiffusionConfig& diffusion) {
  planner::ModelOptions options;
  switch (model.architecture()) {
    case v1::ARCHITECTURE_UNET:
      options.architecture = planner::Architecture::kUNet;
      break;
    case v1::ARCHITECTURE_DIT:
      options.architecture = planner::Architecture::kDiT;
      break;
    case v1::ARCHITECTURE_CHI_UNET:
      options.architecture = planner::Architecture::kChiUNet;
      break;
    default:
      options.architecture = planner::Architecture::kEqNet;
  }
  options.kernels = model.kernels() == v1::KERNELS_REFERENCE ? planner::Kernels::kReference
                                                             : planner::Kernels::kFast;
  const v1::EqNetConfig& e = model.eqnet();
  options.eqnet.channels = Or<int64_t>(e.channels(), options.eqnet.channels);
  options.eqnet.depth = Or<int64_t>(e.depth(), options.eqnet.depth);
  options.eqnet.kernel_expansion_rate =
      Or<int64_t>(e.kernel_expansion_rate(), options.eqnet.kernel_expansion_rate);
  options.eqnet.base_kernel = Or<int64_t>(e.base_kernel(), options.eqnet.base_kernel);
  options.eqnet.padding = PaddingFrom(e.padding());
  options.eqnet.positional_encoding = EncodingFrom(e.positional_encoding());
  options.eqnet.fourier_features = e.fourier_features();
  const v1::UNetConfig& u = model.unet();
  options.unet.model_dim = Or<int64_t>(u.model_dim(), options.unet.model_dim);
  if (u.dim_mults_size() > 0)
    options.unet.dim_mults.assign(u.dim_mults().begin(), u.dim_mults().end());
  options.unet.kernel_size = Or<int64_t>(u.kernel_size(), options.unet.kernel_size);
  options.unet.fourier_features = u.fourier_features();
  const v1::DiTConfig& d = model.dit();
  options.dit.d_model = Or<int64_t>(d.d_model(), options.dit.d_model);
  options.dit.depth = Or<int64_t>(d.depth(), options.dit.depth);
  options.dit.heads = Or<int64_t>(d.heads(), options.dit.heads);
  options.dit.fourier_features = d.fourier_features();
  const v1::ChiUNetConfig& c = model.chi_unet();
  options.chi_unet.model_dim = Or<int64_t>(c.model_dim(), options.chi_unet.model_dim);
  if (c.dim_mults_size() > 0)
    options.chi_unet.dim_mults.assign(c.dim_mults().begin(), c.dim_mults().end());
  options.chi_unet.kernel_size = Or<int64_t>(c.kernel_size(), options.chi_unet.kernel_size);
  options.chi_unet.observation_states = c.observation_states();
  options.chi_unet.goal_condition = c.goal_condition();
  options.chi_unet.fourier_features = c.fourier_features();
  options.neighbour_overlap = model.neighbour_overlap();
  options.time_embedding_dim = model.time_embedding_dim();
  options.integer_time_embedding = diffusion.integer_time_embedding();
  return options;
}

planner::DiffusionOptions DiffusionOptionsFrom(const v1::DiffusionConfig& diffusion) {
  planner::DiffusionOptions options;
  options.schedule = diffusion.schedule() == v1::NOISE_SCHEDULE_LINEAR ? planner::Schedule::kLinear
                                                                       : planner::Schedule::kCosine;
  options.form = diffusion.form() == v1::TIME_FORM_DISCRETE ? planner::TimeForm::kDiscrete
                                                            : planner::TimeForm::kContinuous;
  options.train_steps = Or<int64_t>(diffusion.train_steps(), options.train_steps);
  options.prediction = diffusion.prediction() == v1::PREDICTION_TARGET_CLEAN
                           ? planner::Prediction::kClean
                           : planner::Prediction::kNoise;
  options.time_scale = Or(diffusion.time_scale(), options.time_scale);
  return options;
}

planner::TrainOptions TrainOptionsFrom(const v1::TrainConfig& train, bool pin_goal) {
  planner::TrainOptions options;
  options.steps = train.steps();
  options.batch_size = Or<int64_t>(train.batch_size(), options.batch_size);
  options.learning_rate = Or(train.learning_rate(), options.learning_rate);
  options.warmup_steps = train.warmup_steps();
  options.weight_decay = Or(train.weight_decay(), options.weight_decay);
  options.grad_clip = train.grad_clip();
  options.ema_rate = Or(train.ema_rate(), options.ema_rate);
  options.horizon = Or<int64_t>(train.horizon(), options.horizon);
  options.skip = Or<int64_t>(train.skip(), options.skip);
  options.shift_augmentation = train.shift_augmentation();
  options.fixed_first_states = train.free_start() ? 0 : 1;
  options.fixed_last_states = pin_goal ? Or(train.goal_states(), 3) : 0;
  options.seed = train.seed();
  options.endpoint_conditions = train.endpoint_conditions();
  options.inpaint_endpoint_conditions = train.inpaint_endpoint_conditions();
  options.start_windows = train.start_windows();
  options.bf16 = train.bf16();
  return options;
}

planner::SamplerOptions SamplerOptionsFrom(const v1::SampleConfig& sample) {
  planner::SamplerOptions options;
  options.kind = sample.sampler() == v1::SAMPLER_DDIM ? planner::SamplerKind::kDdim
                                                      : planner::SamplerKind::kDdpm;
  options.steps = Or<int64_t>(sample.steps(), options.steps);
  options.temperature = Or(sample.temperature(), options.temperature);
  options.seed = sample.seed();
  options.clip = sample.unclipped() ? 0.0 : 1.0;
  options.bf16 = sample.bf16();
  return options;
}

std::vector<torch::Tensor> TrajectoryTensors(const v1::Dataset& dataset) {
  std::vector<torch::Tensor> trajectories;
  const int64_t dim = dataset.state_dim();
  for (const v1::TrajectoryRecord& record : dataset.trajectories()) {
    const int64_t length = dim > 0 ? record.states_size() / dim : 0;
    trajectories.push_back(
        torch::from_blob(const_cast<float*>(record.states().data()), {length, dim}, torch::kFloat32)
            .clone());
  }
  return trajectories;
}

absl::StatusOr<TrainedModel> LoadTrainedModel(std::string_view checkpoint_bytes) {
  TrainedModel trained;
  STITCHLAB_ASSIGN_OR_RETURN(trained.checkpoint, planner::DecodeCheckpoint(checkpoint_bytes));
  if (!trained.spec.ParseFromString(trained.checkpoint.model_config)) {
    return absl::DataLossError("checkpoint: model_config is not a stitchlab.v1.TrainSpec");
  }
  STITCHLAB_ASSIGN_OR_RETURN(
      trained.model,
      planner::MakeDenoiser(ModelOptionsFrom(trained.spec.model(), trained.spec.diffusion()),
                            trained.checkpoint.normalizer.dim(), trained.checkpoint.train.horizon));
  STITCHLAB_RETURN_IF_ERROR(planner::LoadModuleState(trained.checkpoint.ema, *trained.model));
  trained.model->eval();
  return trained;
}

}  // namespace stitchlab::worker
