#include "worker/planner/train/trainer.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "worker/planner/fast/fused_update.h"
#include "worker/planner/precision.h"

namespace stitchlab::planner {
namespace {

// The calling thread's LibTorch intra-op thread count, set for a scope. A data-parallel step
// runs its own work (window draws, gradient sums, the update) on the team and on one thread of
// the caller: a two-thread region on the caller would leave OpenMP's pool thread spinning
// (libgomp's default wait policy) on a core that a share needs. OpenMP's own setting, which is
// per thread and what at::get_num_threads reads: at::set_num_threads would also rebuild
// LibTorch's process-wide pthreadpool at every change.
class ScopedIntraOpThreads {
 public:
  explicit ScopedIntraOpThreads(int threads) : previous_(at::get_num_threads()) {
    omp_set_num_threads(threads);
  }
  ~ScopedIntraOpThreads() { omp_set_num_threads(previous_); }
  ScopedIntraOpThreads(const ScopedIntraOpThreads&) = delete;
  ScopedIntraOpThreads& operator=(const ScopedIntraOpThreads&) = delete;

 private:
  int previous_;
};

absl::Status ValidateOptions(const TrainOptions& options) {
  const auto bad = [](const char* field, const auto& value, const char* rule) {
    return absl::InvalidArgumentError(
        absl::StrCat("train.", field, " must be ", rule, ", got ", value));
  };
  if (options.steps < 1) return bad("steps", options.steps, "> 0");
  if (options.batch_size < 1) return bad("batch_size", options.batch_size, "> 0");
  if (!(options.learning_rate > 0)) return bad("learning_rate", options.learning_rate, "> 0");
  if (options.warmup_steps < 0 || options.warmup_steps >= options.steps) {
    return bad("warmup_steps", options.warmup_steps, "in [0, steps)");
  }
  if (!(options.weight_decay >= 0)) return bad("weight_decay", options.weight_decay, ">= 0");
  if (!(options.grad_clip >= 0)) return bad("grad_clip", options.grad_clip, ">= 0");
  if (!(options.ema_rate >= 0 && options.ema_rate <= 1)) {
    return bad("ema_rate", options.ema_rate, "in [0, 1]");
  }
  if (!(options.start_windows >= 0 && options.start_windows <= 1)) {
    return bad("start_windows", options.start_windows, "in [0, 1]");
  }
  if (!(options.endpoint_conditions >= 0 && options.endpoint_conditions <= 1)) {
    return bad("endpoint_conditions", options.endpoint_conditions, "in [0, 1]");
  }
  if (options.horizon < 1) return bad("horizon", options.horizon, "> 0");
  if (options.skip < 1) return bad("skip", options.skip, "> 0");
  if (options.fixed_first_states < 0 || options.fixed_last_states < 0 ||
      options.fixed_first_states + options.fixed_last_states >= options.horizon) {
    return bad("fixed_first_states + fixed_last_states",
               options.fixed_first_states + options.fixed_last_states,
               "in [0, horizon) with both parts >= 0");
  }
  return absl::OkStatus();
}

// Normalises the trajectories and windows them: `history` states that a conditioned network reads
// (DenoiserImpl::condition_states), then the horizon it denoises. Closed-loop execution's first
// plan reads the start repeated as its history (worker/study/closed_loop.cc), so each trajectory
// is preceded by (history − 1)·skip copies of its first state: the windows whose history reaches
// before a demonstration's start see the same (Chi et al.'s padding before the first
// observation), and the demonstration's first planned states are trained on.
absl::StatusOr<WindowDataset> MakeWindows(const std::vector<torch::Tensor>& trajectories,
                                          const Normalizer& normalizer, const TrainOptions& options,
                                          int64_t history) {
  std::vector<torch::Tensor> normalised;
  for (size_t i = 0; i < trajectories.size(); ++i) {
    const torch::Tensor& trajectory = trajectories[i];
    if (trajectory.dim() != 2 || trajectory.size(1) != normalizer.dim()) {
      return absl::InvalidArgumentError(absl::StrCat("trainer: trajectory ", i, " must be [L, ",
                                                     normalizer.dim(), "] (the normaliser's D)"));
    }
    torch::Tensor states = normalizer.Normalize(trajectory.to(torch::kFloat32));
    if (history > 1) {
      const int64_t pad = (history - 1) * options.skip;
      states = torch::cat({states.slice(0, 0, 1).expand({pad, states.size(1)}), states}, 0);
    }
    normalised.push_back(states);
  }
  return WindowDataset::Create(normalised, history + options.horizon, options.skip);
}

// Splits parameters [0, n) into `threads` consecutive ranges of about equal element counts:
// thread t takes [ranges[t], ranges[t + 1]).
std::vector<size_t> RangesBySize(const std::vector<torch::Tensor>& parameters, size_t threads) {
  int64_t total = 0;
  for (const torch::Tensor& p : parameters) total += p.numel();
  std::vector<size_t> ranges(1, 0);
  int64_t seen = 0;
  for (size_t i = 0; i < parameters.size(); ++i) {
    seen += parameters[i].numel();
    // Close thread t's range once it holds its share of the elements.
    while (ranges.size() < threads &&
           seen * static_cast<int64_t>(threads) >= total * static_cast<int64_t>(ranges.size())) {
      ranges.push_back(i + 1);
    }
  }
  while (ranges.size() <= threads) ranges.push_back(parameters.size());
  return ranges;
}

}  // namespace

Trainer::Trainer(std::shared_ptr<DenoiserImpl> model, std::string model_config, Diffusion diffusion,
                 const TrainOptions& options, Normalizer normalizer, WindowDataset windows)
    : model_(std::move(model)),
      model_config_(std::move(model_config)),
      diffusion_(std::move(diffusion)),
      options_(options),
      normalizer_(std::move(normalizer)),
      windows_(std::move(windows)),
      generator_(MakeGenerator(options.seed)) {
  if (options_.fixed_first_states + options_.fixed_last_states > 0) {
    mask_ = torch::zeros({1, options_.horizon, windows_.state_dim()}, torch::kBool);
    mask_.slice(1, 0, options_.fixed_first_states).fill_(true);
    mask_.slice(1, options_.horizon - options_.fixed_last_states).fill_(true);
  }
  parameters_ = model_->parameters();
  for (const torch::Tensor& parameter : parameters_) ema_.push_back(parameter.detach().clone());
  optimizer_ = std::make_unique<torch::optim::AdamW>(
      parameters_,
      torch::optim::AdamWOptions(options_.learning_rate).weight_decay(options_.weight_decay));
}

absl::StatusOr<std::unique_ptr<Trainer>> Trainer::Create(
    std::shared_ptr<DenoiserImpl> model, std::string model_config,
    const std::vector<torch::Tensor>& trajectories, const DiffusionOptions& diffusion,
    const TrainOptions& options) {
  if (model == nullptr) return absl::InvalidArgumentError("trainer: no model");
  absl::StatusOr<Diffusion> process = Diffusion::Create(diffusion);
  if (!process.ok()) return process.status();
  if (absl::Status status = ValidateOptions(options); !status.ok()) return status;
  if (trajectories.empty() || trajectories[0].dim() != 2) {
    return absl::InvalidArgumentError("trainer: the dataset is empty or not [L, D] trajectories");
  }
  absl::StatusOr<Normalizer> normalizer = options.normalize
                                              ? Normalizer::Fit(trajectories)
                                              : Normalizer::Identity(trajectories[0].size(1));
  if (!normalizer.ok()) return normalizer.status();
  absl::StatusOr<WindowDataset> windows =
      MakeWindows(trajectories, *normalizer, options, model->condition_states());
  if (!windows.ok()) return windows.status();
  return std::unique_ptr<Trainer>(new Trainer(std::move(model), std::move(model_config),
                                              *std::move(process), options, *std::move(normalizer),
                                              *std::move(windows)));
}

absl::StatusOr<std::unique_ptr<Trainer>> Trainer::Resume(
    std::string_view checkpoint, const ModelFactory& factory,
    const std::vector<torch::Tensor>& trajectories) {
  absl::StatusOr<Checkpoint> decoded = DecodeCheckpoint(checkpoint);
  if (!decoded.ok()) return decoded.status();
  absl::StatusOr<std::shared_ptr<DenoiserImpl>> model = factory(*decoded);
  if (!model.ok()) return model.status();
  return Resume(*decoded, *std::move(model), trajectories);
}

absl::StatusOr<std::unique_ptr<Trainer>> Trainer::Resume(
    const Checkpoint& checkpoint, std::shared_ptr<DenoiserImpl> model,
    const std::vector<torch::Tensor>& trajectories) {
  if (model == nullptr) return absl::InvalidArgumentError("trainer: no model");
  absl::StatusOr<Diffusion> process = Diffusion::Create(checkpoint.diffusion);
  if (!process.ok()) return process.status();
  if (absl::Status status = ValidateOptions(checkpoint.train); !status.ok()) return status;
  if (checkpoint.step < 0 || checkpoint.step > checkpoint.train.steps) {
    return absl::DataLossError(absl::StrCat("checkpoint: step ", checkpoint.step, " outside [0, ",
                                            checkpoint.train.steps, "]"));
  }
  absl::StatusOr<WindowDataset> windows =
      MakeWindows(trajectories, checkpoint.normalizer, checkpoint.train, model->condition_states());
  if (!windows.ok()) return windows.status();
  std::unique_ptr<Trainer> trainer(new Trainer(std::move(model), checkpoint.model_config,
                                               *std::move(process), checkpoint.train,
                                               checkpoint.normalizer, *std::move(windows)));
  if (absl::Status status = LoadModuleState(checkpoint.weights, *trainer->model_); !status.ok()) {
    return status;
  }
  for (size_t i = 0; i < trainer->ema_.size(); ++i) {
    if (i >= checkpoint.ema.size() || checkpoint.ema[i].first != checkpoint.weights[i].first ||
        checkpoint.ema[i].second.sizes() != trainer->ema_[i].sizes()) {
      return absl::DataLossError(absl::StrCat("checkpoint: EMA tensor ", i, " does not match"));
    }
    trainer->ema_[i].copy_(checkpoint.ema[i].second);
  }
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(checkpoint.optimizer_state.data(), checkpoint.optimizer_state.size());
    trainer->optimizer_->load(archive);
    trainer->generator_.set_state(checkpoint.rng_state);
  } catch (const c10::Error& error) {
    return absl::DataLossError(absl::StrCat("checkpoint: bad optimizer or generator state: ",
                                            error.what_without_backtrace()));
  }
  trainer->step_ = checkpoint.step;
  return trainer;
}

double Trainer::LearningRate(int64_t step) const {
  constexpr double kPi = 3.14159265358979323846;
  const int64_t warmup = options_.warmup_steps;
  if (step < warmup) {
    return options_.learning_rate * static_cast<double>(step + 1) / static_cast<double>(warmup);
  }
  return options_.learning_rate * 0.5 *
         (1.0 + std::cos(kPi * static_cast<double>(step - warmup) /
                         static_cast<double>(options_.steps - warmup)));
}

absl::StatusOr<double> Trainer::Step() {
  try {
    const int shares =
        options_.data_parallel
            ? static_cast<int>(std::min<int64_t>(at::get_num_threads(), options_.batch_size))
            : 1;
    std::optional<ScopedIntraOpThreads> one_thread;
    if (shares > 1) {
      if (team_ == nullptr || team_->size() != shares) {
        team_ = std::make_unique<ThreadTeam>(shares);
        team_ranges_ = RangesBySize(parameters_, static_cast<size_t>(shares));
      }
      one_thread.emplace(1);
    }
    const double learning_rate = LearningRate(step_);
    for (torch::optim::OptimizerParamGroup& group : optimizer_->param_groups()) {
      static_cast<torch::optim::AdamWOptions&>(group.options()).lr(learning_rate);
    }
    const torch::Tensor drawn =
        windows_.Draw(options_.batch_size, options_.start_windows, generator_);
    torch::Tensor batch = windows_.Gather(drawn);
    if (options_.shift_augmentation) batch = ShiftAugment(batch, generator_);
    // A conditioned network reads the window's first states and denoises the rest; a
    // goal-reading one also reads its demonstration's last state.
    const int64_t history = model_->condition_states();
    torch::Tensor observations;
    if (history > 0) {
      observations = batch.slice(1, 0, history);
      batch = batch.slice(1, history);
    }
    if (model_->reads_goal()) {
      const torch::Tensor goals = windows_.Goals(drawn).unsqueeze(1);
      observations = observations.defined() ? torch::cat({observations, goals}, 1) : goals;
    }
    model_->train();
    const LossTerms terms = diffusion_.DrawLossTerms(
        batch, mask_, generator_, observations,
        {options_.endpoint_conditions, options_.inpaint_endpoint_conditions},
        model_->neighbour_overlap());
    absl::StatusOr<double> value = LossAndGradients(terms, shares);
    if (!value.ok()) return value.status();
    if (options_.grad_clip > 0) torch::nn::utils::clip_grad_norm_(parameters_, options_.grad_clip);
    if (options_.fused_update) {
      FusedUpdate(/*on_team=*/shares > 1);
    } else {
      optimizer_->step();
      torch::NoGradGuard no_grad;
      // LibTorch's optimisers may write through .data(), which leaves the version counters
      // that tell the fast path's packed weights as they were.
      for (torch::Tensor& p : parameters_) p.unsafeGetTensorImpl()->bump_version();
      for (size_t i = 0; i < ema_.size(); ++i) {
        ema_[i].mul_(options_.ema_rate).add_(parameters_[i].detach(), 1.0 - options_.ema_rate);
      }
    }
    ++step_;
    return *value;
  } catch (const c10::Error& error) {
    return absl::InternalError(
        absl::StrCat("training step ", step_ + 1, " failed: ", error.what_without_backtrace()));
  }
}

absl::StatusOr<double> Trainer::LossAndGradients(const LossTerms& terms, int shares) {
  double value = 0;
  if (shares > 1) {
    value = ShareLossesAndGradients(terms, shares);
  } else {
    optimizer_->zero_grad();
    torch::Tensor loss;
    {
      ScopedBf16Compute compute(options_.bf16);
      loss = Diffusion::LossOf(*model_, terms);
    }
    value = loss.item<double>();
    if (std::isfinite(value)) loss.backward();
  }
  if (!std::isfinite(value)) {
    return absl::InternalError(absl::StrCat("training diverged: loss ", value, " at step ",
                                            step_ + 1, " of ", options_.steps));
  }
  return value;
}

double Trainer::ShareLossesAndGradients(const LossTerms& terms, int shares) {
  const int64_t batch = terms.batch();
  std::vector<double> losses(shares);
  std::vector<torch::autograd::variable_list> grads(shares);
  team_->Run([&](int share) {
    const int64_t begin = batch * share / shares, end = batch * (share + 1) / shares;
    const double weight = static_cast<double>(end - begin) / static_cast<double>(batch);
    torch::Tensor loss;
    {
      ScopedBf16Compute compute(options_.bf16);
      loss = Diffusion::LossOf(*model_, terms.Slice(begin, end)) * weight;
    }
    losses[share] = loss.item<double>();
    if (!std::isfinite(losses[share])) return;
    grads[share] = torch::autograd::grad({loss}, parameters_, /*grad_outputs=*/{},
                                         /*retain_graph=*/false, /*create_graph=*/false,
                                         /*allow_unused=*/true);
  });
  double value = 0;
  for (double loss : losses) value += loss;
  if (!std::isfinite(value)) return value;
  // Each parameter's gradient is summed in share order, whichever thread sums it.
  ForEachParameterOnTeam([&](size_t i) {
    torch::NoGradGuard no_grad;
    torch::Tensor sum;
    for (const torch::autograd::variable_list& share : grads) {
      if (!share[i].defined()) continue;
      sum = sum.defined() ? sum + share[i] : share[i];
    }
    parameters_[i].mutable_grad() = sum;
  });
  return value;
}

void Trainer::ForEachParameterOnTeam(const std::function<void(size_t)>& work) {
  team_->Run([&](int t) {
    for (size_t i = team_ranges_[t]; i < team_ranges_[t + 1]; ++i) work(i);
  });
}

void Trainer::FusedUpdate(bool on_team) {
  torch::NoGradGuard no_grad;
  const auto& group = optimizer_->param_groups().at(0);
  const auto& options = static_cast<const torch::optim::AdamWOptions&>(group.options());
  const double beta1 = std::get<0>(options.betas()), beta2 = std::get<1>(options.betas());
  auto& states = optimizer_->state();
  // AdamW's own state, under its own key, so that either update continues the other; found or
  // made here, on this thread (the state map is not safe to change from several).
  std::vector<torch::optim::AdamWParamState*> slots(parameters_.size(), nullptr);
  for (size_t i = 0; i < parameters_.size(); ++i) {
    const torch::Tensor& p = parameters_[i];
    if (!p.grad().defined()) continue;
    TORCH_CHECK(p.is_contiguous() && p.scalar_type() == torch::kFloat32 &&
                    p.grad().scalar_type() == torch::kFloat32,
                "fused update: parameter ", i, " is not contiguous float32");
    std::unique_ptr<torch::optim::OptimizerParamState>& slot =
        states[c10::guts::to_string(p.unsafeGetTensorImpl())];
    if (slot == nullptr) {
      auto fresh = std::make_unique<torch::optim::AdamWParamState>();
      fresh->step(0);
      fresh->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
      fresh->exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
      slot = std::move(fresh);
    }
    slots[i] = static_cast<torch::optim::AdamWParamState*>(slot.get());
  }
  const auto update = [&](size_t i) {
    if (slots[i] == nullptr) return;
    torch::Tensor& p = parameters_[i];
    torch::optim::AdamWParamState& state = *slots[i];
    const torch::Tensor grad = p.grad().contiguous();
    state.step(state.step() + 1);
    const double bias_correction1 = 1 - std::pow(beta1, state.step());
    const double bias_correction2 = 1 - std::pow(beta2, state.step());
    const fast::AdamWEmaStep step{static_cast<float>(1 - options.lr() * options.weight_decay()),
                                  static_cast<float>(beta1),
                                  static_cast<float>(1 - beta1),
                                  static_cast<float>(beta2),
                                  static_cast<float>(1 - beta2),
                                  static_cast<float>(std::sqrt(bias_correction2)),
                                  static_cast<float>(options.eps()),
                                  static_cast<float>(-options.lr() / bias_correction1),
                                  static_cast<float>(options_.ema_rate),
                                  static_cast<float>(1 - options_.ema_rate)};
    fast::AdamWEmaUpdate(p.data_ptr<float>(), grad.data_ptr<float>(),
                         state.exp_avg().data_ptr<float>(), state.exp_avg_sq().data_ptr<float>(),
                         ema_[i].data_ptr<float>(), p.numel(), step);
    // Written through pointers: the version counters tell the fast path's weight packs.
    p.unsafeGetTensorImpl()->bump_version();
    ema_[i].unsafeGetTensorImpl()->bump_version();
  };
  if (on_team) {
    ForEachParameterOnTeam(update);
  } else {
    for (size_t i = 0; i < parameters_.size(); ++i) update(i);
  }
}

absl::Status Trainer::Train(const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  const int64_t first = step_;
  while (step_ < options_.steps) {
    const double learning_rate = LearningRate(step_);
    absl::StatusOr<double> loss = Step();
    if (!loss.ok()) return loss.status();
    if (!progress) continue;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = seconds > 0 ? static_cast<double>(step_ - first) / seconds : 0.0;
    if (absl::Status status =
            progress(TrainProgress{step_, options_.steps, *loss, learning_rate, rate});
        !status.ok()) {
      return status;
    }
  }
  return absl::OkStatus();
}

NamedTensors Trainer::EmaState() const {
  NamedTensors state = ModuleState(*model_);
  for (size_t i = 0; i < ema_.size(); ++i) state[i].second = ema_[i].clone();
  return state;
}

absl::Status Trainer::CopyEmaTo(torch::nn::Module& target) const {
  return LoadModuleState(EmaState(), target);
}

absl::StatusOr<Checkpoint> Trainer::Snapshot() const {
  Checkpoint checkpoint;
  checkpoint.model_config = model_config_;
  checkpoint.diffusion = diffusion_.options();
  checkpoint.train = options_;
  checkpoint.step = step_;
  checkpoint.normalizer = normalizer_;
  checkpoint.weights = ModuleState(*model_);
  checkpoint.ema = EmaState();
  try {
    torch::serialize::OutputArchive archive;
    optimizer_->save(archive);
    std::ostringstream bytes;
    archive.save_to(bytes);
    checkpoint.optimizer_state = bytes.str();
    checkpoint.rng_state = generator_.get_state();
  } catch (const c10::Error& error) {
    return absl::InternalError(absl::StrCat("checkpoint: saving optimizer state failed: ",
                                            error.what_without_backtrace()));
  }
  return checkpoint;
}

absl::StatusOr<std::string> Trainer::SaveCheckpoint() const {
  absl::StatusOr<Checkpoint> checkpoint = Snapshot();
  if (!checkpoint.ok()) return checkpoint.status();
  return EncodeCheckpoint(*checkpoint);
}

}  // namespace stitchlab::planner
