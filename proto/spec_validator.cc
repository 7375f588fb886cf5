#include "proto/spec_validator.h"

#include <cmath>
#include <map>
#include <set>

#include "absl/strings/str_cat.h"

namespace stitchlab {
namespace {

using v1::JobKind;

// Collects the first error found; later checks are no-ops once one failed.
class Checker {
 public:
  void Require(bool ok, const std::string& field, const std::string& message) {
    if (!error_ && !ok) error_ = FieldError{field, message};
  }
  void Int(int64_t value, int64_t lo, int64_t hi, const std::string& field) {
    Require(value >= lo && value <= hi, field,
            absl::StrCat("must be in [", lo, ", ", hi, "], got ", value));
  }
  void Real(double value, double lo, double hi, const std::string& field) {
    Require(std::isfinite(value) && value >= lo && value <= hi, field,
            absl::StrCat("must be a finite number in [", lo, ", ", hi, "], got ", value));
  }
  std::optional<FieldError> error() const { return error_; }

 private:
  std::optional<FieldError> error_;
};

void CheckCollect(const v1::CollectConfig& c, Checker& k) {
  k.Require(c.task().kind() != v1::TASK_KIND_UNSPECIFIED, "task.kind",
            "required (maze, maze_gc, block_stack, well_plate, lights, didactic)");
  const v1::MazeConfig& m = c.task().maze();
  k.Require(m.size() == 0 || (m.size() >= 2 && m.size() <= 64), "task.maze.size",
            absl::StrCat("must be in [2, 64] (0 = default 5), got ", m.size()));
  k.Int(m.episode_steps(), 0, 1'000'000, "task.maze.episode_steps");
  k.Int(m.kill_after_steps(), 0, 1'000'000, "task.maze.kill_after_steps");
  k.Real(m.action_noise(), 0, 1, "task.maze.action_noise");
  k.Real(m.max_step(), 0, 1, "task.maze.max_step");
  k.Int(c.task().episode_steps(), 0, 100'000, "task.episode_steps");
  k.Real(c.task().keypoint_noise(), 0, 0.01, "task.keypoint_noise");
  k.Int(c.task().presses(), 0, 16, "task.presses");
  k.Int(c.task().dwell_steps(), 0, 100, "task.dwell_steps");
  k.Int(c.count(), 1, 1'000'000, "count");
}

void CheckModel(const v1::ModelConfig& m, Checker& k) {
  k.Require(m.architecture() != v1::ARCHITECTURE_UNSPECIFIED, "model.architecture",
            "required (eqnet, unet, dit, chi_unet)");
  k.Int(m.time_embedding_dim(), 0, 4096, "model.time_embedding_dim");
  k.Require(m.time_embedding_dim() % 2 == 0, "model.time_embedding_dim",
            "must be even (sinusoidal embedding)");
  const v1::EqNetConfig& e = m.eqnet();
  k.Int(e.channels(), 0, 4096, "model.eqnet.channels");
  k.Int(e.depth(), 0, 1000, "model.eqnet.depth");
  k.Int(e.kernel_expansion_rate(), 0, 1000, "model.eqnet.kernel_expansion_rate");
  k.Int(e.base_kernel(), 0, 255, "model.eqnet.base_kernel");
  k.Int(e.fourier_features(), 0, 256, "model.eqnet.fourier_features");
  k.Require(e.base_kernel() == 0 || e.base_kernel() % 2 == 1, "model.eqnet.base_kernel",
            absl::StrCat("must be odd (same-length convolution), got ", e.base_kernel()));
  const v1::UNetConfig& u = m.unet();
  k.Int(u.model_dim(), 0, 4096, "model.unet.model_dim");
  k.Int(u.dim_mults_size(), 0, 8, "model.unet.dim_mults");
  for (int i = 0; i < u.dim_mults_size(); ++i) {
    k.Int(u.dim_mults(i), 1, 64, absl::StrCat("model.unet.dim_mults[", i, "]"));
  }
  k.Int(u.kernel_size(), 0, 255, "model.unet.kernel_size");
  k.Int(u.fourier_features(), 0, 256, "model.unet.fourier_features");
  k.Require(u.kernel_size() == 0 || u.kernel_size() % 2 == 1, "model.unet.kernel_size",
            absl::StrCat("must be odd, got ", u.kernel_size()));
  const v1::ChiUNetConfig& c = m.chi_unet();
  k.Int(c.model_dim(), 0, 4096, "model.chi_unet.model_dim");
  k.Require(c.model_dim() % 8 == 0, "model.chi_unet.model_dim",
            absl::StrCat("must be a multiple of 8 (GroupNorm), got ", c.model_dim()));
  k.Int(c.dim_mults_size(), 0, 8, "model.chi_unet.dim_mults");
  for (int i = 0; i < c.dim_mults_size(); ++i) {
    k.Int(c.dim_mults(i), 1, 64, absl::StrCat("model.chi_unet.dim_mults[", i, "]"));
  }
  k.Int(c.kernel_size(), 0, 255, "model.chi_unet.kernel_size");
  k.Require(c.kernel_size() == 0 || c.kernel_size() % 2 == 1, "model.chi_unet.kernel_size",
            absl::StrCat("must be odd, got ", c.kernel_size()));
  k.Int(c.observation_states(), 0, 64, "model.chi_unet.observation_states");
  k.Int(c.fourier_features(), 0, 256, "model.chi_unet.fourier_features");
  k.Require(!c.goal_condition() || m.architecture() == v1::ARCHITECTURE_CHI_UNET,
            "model.chi_unet.goal_condition", "is the Chi U-Net's (architecture: chi_unet)");
  k.Int(m.neighbour_overlap(), 0, 10'000, "model.neighbour_overlap");
  const v1::DiTConfig& d = m.dit();
  k.Int(d.d_model(), 0, 8192, "model.dit.d_model");
  k.Int(d.depth(), 0, 256, "model.dit.depth");
  k.Int(d.heads(), 0, 256, "model.dit.heads");
  const int d_model = d.d_model() == 0 ? 256 : d.d_model();
  const int heads = d.heads() == 0 ? 4 : d.heads();
  k.Require(heads <= 0 || d_model % heads == 0, "model.dit.heads",
            absl::StrCat("must divide d_model ", d_model, ", got ", heads));
}

// A train stage's window in planned states: train.horizon, or TrainConfig's default.
int64_t HorizonOf(const v1::TrainConfig& t) { return t.horizon() > 0 ? t.horizon() : 64; }

void CheckTrain(const v1::TrainSpec& s, Checker& k) {
  CheckModel(s.model(), k);
  k.Int(s.diffusion().train_steps(), 0, 100'000, "diffusion.train_steps");
  k.Real(s.diffusion().time_scale(), 0, 1e6, "diffusion.time_scale");
  const v1::TrainConfig& t = s.train();
  k.Int(t.steps(), 1, 100'000'000, "train.steps");
  k.Int(t.batch_size(), 0, 65'536, "train.batch_size");
  k.Real(t.learning_rate(), 0, 1, "train.learning_rate");
  k.Real(t.weight_decay(), 0, 1, "train.weight_decay");
  k.Real(t.grad_clip(), 0, 1e6, "train.grad_clip");
  k.Real(t.ema_rate(), 0, 0.999999, "train.ema_rate");
  k.Int(t.horizon(), 0, 100'000, "train.horizon");
  k.Int(t.skip(), 0, 10'000, "train.skip");
  k.Int(t.checkpoint_every(), 0, 100'000'000, "train.checkpoint_every");
  k.Int(t.keep_checkpoints(), 0, 1000, "train.keep_checkpoints");
  k.Int(t.warmup_steps(), 0, t.steps() - 1, "train.warmup_steps");
  k.Int(t.snapshot_every(), 0, t.steps(), "train.snapshot_every");
  k.Int(t.threads(), 0, 256, "train.threads");
  k.Int(t.goal_states(), 0, 100'000, "train.goal_states");
  k.Require(t.goal_states() == 0 ||
                (s.model().neighbour_overlap() == 0 && !s.model().chi_unet().goal_condition()),
            "train.goal_states",
            "pins a window's last states to its goal; a network that reads its goal "
            "(model.chi_unet.goal_condition) or a chunk network pins none");
  k.Real(t.endpoint_conditions(), 0, 1, "train.endpoint_conditions");
  k.Real(t.start_windows(), 0, 1, "train.start_windows");
  k.Require(t.endpoint_conditions() == 0 || s.model().neighbour_overlap() > 0,
            "train.endpoint_conditions", "needs a chunk network (model.neighbour_overlap)");
  k.Require(!t.inpaint_endpoint_conditions() || t.endpoint_conditions() > 0,
            "train.inpaint_endpoint_conditions",
            "inpaints the endpoint-conditioned sides; it needs train.endpoint_conditions > 0");
  // A CompDiffuser chunk network's architecture runs on the window and both overlaps.
  const int overlap = s.model().neighbour_overlap();
  const int network_horizon = static_cast<int>(HorizonOf(t)) + 2 * overlap;
  const std::string with_overlaps =
      overlap > 0 ? std::string(" (train.horizon + 2 · model.neighbour_overlap)") : std::string();
  if (s.model().architecture() == v1::ARCHITECTURE_UNET) {
    k.Require(network_horizon % 8 == 0, "train.horizon",
              absl::StrCat("must be divisible by 8 for the U-Net", with_overlaps, ", got ",
                           network_horizon));
  }
  if (overlap > 0) {
    k.Require(2 * overlap <= network_horizon - 2 * overlap, "model.neighbour_overlap",
              absl::StrCat("must be at most train.horizon / 2, got ", overlap));
    k.Require(t.free_start(), "train.free_start",
              "must be true with model.neighbour_overlap: a chunk's first state is known only "
              "for the plan's first chunk");
    k.Require(s.model().chi_unet().observation_states() == 0, "model.neighbour_overlap",
              "a chunk network reads its neighbours, not an observation history; drop "
              "model.chi_unet.observation_states");
    k.Require(!s.model().chi_unet().goal_condition(), "model.neighbour_overlap",
              "a chunk network reads its neighbours, not a goal; drop "
              "model.chi_unet.goal_condition");
  }
  if (s.model().architecture() == v1::ARCHITECTURE_CHI_UNET) {
    const int levels =
        s.model().chi_unet().dim_mults_size() > 0 ? s.model().chi_unet().dim_mults_size() : 3;
    const int factor = 1 << (levels - 1);
    k.Require(network_horizon % factor == 0, "train.horizon",
              absl::StrCat("must be divisible by ", factor, " for the Chi U-Net of ", levels,
                           " levels", with_overlaps, ", got ", network_horizon));
    k.Require(s.model().chi_unet().observation_states() == 0 || t.free_start(), "train.free_start",
              "must be true with model.chi_unet.observation_states: the window after the "
              "observed states holds no known state");
  }
}

void CheckSample(const v1::SampleConfig& s, Checker& k) {
  k.Int(s.steps(), 0, 100'000, "steps");
  k.Real(s.temperature(), 0, 100, "temperature");
  k.Int(s.rollouts_per_pair(), 0, 100'000, "rollouts_per_pair");
  k.Int(s.count(), s.rollouts_per_pair() > 0 ? 0 : 1, 1'000'000, "count");
  k.Require(s.rollouts_per_pair() == 0 || s.goal_conditioned(), "rollouts_per_pair",
            "needs goal_conditioned: true (plans per evaluation pair)");
  k.Int(s.batch_size(), 0, 65'536, "batch_size");
  k.Int(s.checkpoint_step(), 0, 100'000'000, "checkpoint_step");
  k.Int(s.execution_horizon(), 0, 100'000, "execution_horizon");
  k.Int(s.chunks(), 0, 64, "chunks");
  k.Require(s.chunks() != 1, "chunks", "a chunked plan needs at least 2 chunks (0: none)");
  k.Require(s.chunks() == 0 || s.execution_horizon() == 0, "chunks",
            "chunked plans are executed open loop; drop execution_horizon or chunks");
  k.Require(s.chunks() > 0 || s.chunk_endpoints() == v1::CHUNK_ENDPOINTS_UNSPECIFIED,
            "chunk_endpoints", "sets how a chunked plan meets its ends; it needs chunks");
  k.Require(s.chunks() > 0 || s.chunk_schedule() == v1::CHUNK_SCHEDULE_UNSPECIFIED,
            "chunk_schedule", "orders a chunked plan's chunks; it needs chunks");
}

void CheckAnalyze(const v1::AnalysisConfig& a, Checker& k) {
  k.Require(a.receptive_field() || a.shift_equivariance(), "receptive_field",
            "an analysis needs receptive_field or shift_equivariance (or both)");
  k.Int(a.samples(), 0, 10'000, "samples");
  k.Int(a.steps(), 0, 100'000, "steps");
  k.Real(a.patch_variance(), 0, 1e6, "patch_variance");
  k.Int(a.patch_width(), 0, 100'000, "patch_width");
  k.Int(a.shift(), 0, 100'000, "shift");
  k.Int(a.checkpoint_step(), 0, 100'000'000, "checkpoint_step");
  k.Int(a.chunks(), 0, 64, "chunks");
  k.Require(a.chunks() != 1, "chunks", "a chunked plan needs at least 2 chunks (0: none)");
  k.Require(a.chunks() == 0 || a.receptive_field(), "chunks",
            "chunks sets the receptive field's plan; it needs receptive_field");
  k.Int(a.executed_states(), 0, 100'000, "executed_states");
  k.Require(a.executed_states() == 0 || a.receptive_field(), "executed_states",
            "executed_states reports the receptive field over the executed plan; it needs "
            "receptive_field");
  k.Require(a.executed_states() == 0 || a.chunks() == 0, "executed_states",
            "a chunked plan's field is measured over its stitched plan (chunks); drop one of "
            "executed_states and chunks");
}

void CheckProbe(const v1::ProbeConfig& p, Checker& k) {
  k.Real(p.sleep_seconds(), 0, 86'400, "sleep_seconds");
  k.Int(p.steps(), 0, 1'000'000, "steps");
  k.Int(p.blob_bytes(), 0, 64 << 20, "blob_bytes");
  k.Int(p.fail_attempts(), 0, 100, "fail_attempts");
}

bool ReadsObservations(const v1::TrainSpec& s) {
  return s.model().architecture() == v1::ARCHITECTURE_CHI_UNET &&
         s.model().chi_unet().observation_states() > 0;
}

bool ReadsGoal(const v1::TrainSpec& s) {
  return s.model().architecture() == v1::ARCHITECTURE_CHI_UNET &&
         s.model().chi_unet().goal_condition();
}

// The planned states after the present one in a train stage's plans: the whole window behind an
// observation encoder, else all but the inpainted first state.
int64_t PlannedFutureStates(const v1::TrainSpec& s) {
  const int64_t horizon = HorizonOf(s.train());
  return ReadsObservations(s) ? horizon : horizon - 1;
}

std::string ErrorText(const FieldError& e) { return absl::StrCat(e.field, ": ", e.message); }

// The checkpoint_step a sample or analyze stage reads (0 = the final weights).
int64_t CheckpointStepOf(const v1::JobSpec& spec) {
  if (spec.has_sample()) return spec.sample().sample().checkpoint_step();
  if (spec.has_analyze()) return spec.analyze().analysis().checkpoint_step();
  return 0;
}

}  // namespace

bool IsSnapshotStep(const v1::TrainConfig& train, int64_t step) {
  if (train.snapshot_every() <= 0 || step <= 0) return false;
  return step == train.steps() || (step < train.steps() && step % train.snapshot_every() == 0);
}

std::string SnapshotOutput(int64_t step) { return absl::StrCat("checkpoint@", step); }

v1::JobKind KindOf(const v1::JobSpec& spec) {
  switch (spec.spec_case()) {
    case v1::JobSpec::kCollect:
      return v1::JOB_KIND_COLLECT;
    case v1::JobSpec::kTrain:
      return v1::JOB_KIND_TRAIN;
    case v1::JobSpec::kSample:
      return v1::JOB_KIND_SAMPLE;
    case v1::JobSpec::kAnalyze:
      return v1::JOB_KIND_ANALYZE;
    case v1::JobSpec::kProbe:
      return v1::JOB_KIND_PROBE;
    case v1::JobSpec::SPEC_NOT_SET:
      break;
  }
  return v1::JOB_KIND_UNSPECIFIED;
}

std::optional<FieldError> ValidateJobSpec(const v1::JobSpec& spec) {
  Checker k;
  switch (spec.spec_case()) {
    case v1::JobSpec::kCollect:
      CheckCollect(spec.collect().collect(), k);
      break;
    case v1::JobSpec::kTrain:
      CheckTrain(spec.train(), k);
      break;
    case v1::JobSpec::kSample:
      CheckSample(spec.sample().sample(), k);
      break;
    case v1::JobSpec::kAnalyze:
      CheckAnalyze(spec.analyze().analysis(), k);
      break;
    case v1::JobSpec::kProbe:
      CheckProbe(spec.probe().probe(), k);
      break;
    case v1::JobSpec::SPEC_NOT_SET:
      k.Require(false, "kind", "required (collect, train, sample, analyze, probe)");
  }
  return k.error();
}

absl::Status ValidateSweepSpec(const v1::SweepSpec& sweep) {
  if (sweep.name().empty()) return absl::InvalidArgumentError("name: required");
  if (sweep.trials_size() == 0) return absl::InvalidArgumentError("trials: a sweep needs one");
  if (sweep.trials_size() > kMaxTrialsPerSweep) {
    return absl::InvalidArgumentError(
        absl::StrCat("trials: at most ", kMaxTrialsPerSweep, ", got ", sweep.trials_size()));
  }
  for (const v1::TrialSpec& trial : sweep.trials()) {
    const std::string where = absl::StrCat("trial ", trial.index());
    if (trial.stages_size() == 0 || trial.stages_size() > kMaxStagesPerTrial) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": stages: must number 1 to ", kMaxStagesPerTrial, ", got ", trial.stages_size()));
    }
    std::map<std::string, const v1::StageSpec*> earlier;
    for (const v1::StageSpec& stage : trial.stages()) {
      const std::string at = absl::StrCat(where, ", stage ", stage.name());
      if (stage.name().empty()) return absl::InvalidArgumentError(where + ": stage name required");
      if (earlier.count(stage.name())) {
        return absl::InvalidArgumentError(at + ": stage name used twice");
      }
      if (auto error = ValidateJobSpec(stage.spec())) {
        return absl::InvalidArgumentError(absl::StrCat(at, ": ", ErrorText(*error)));
      }
      if (stage.max_attempts() < 0 || stage.max_attempts() > 100) {
        return absl::InvalidArgumentError(at + ": max_attempts: must be in [0, 100]");
      }
      if (stage.priority() < -1000 || stage.priority() > 1000) {
        return absl::InvalidArgumentError(at + ": priority: must be in [-1000, 1000]");
      }
      std::set<JobKind> parent_kinds;
      const int64_t checkpoint_step = CheckpointStepOf(stage.spec());
      for (const std::string& parent : stage.depends_on()) {
        auto it = earlier.find(parent);
        if (it == earlier.end()) {
          return absl::InvalidArgumentError(
              absl::StrCat(at, ": after: '", parent, "' is not an earlier stage of the trial"));
        }
        const v1::JobSpec& parent_spec = it->second->spec();
        parent_kinds.insert(KindOf(parent_spec));
        if (stage.spec().has_analyze() && parent_spec.has_train()) {
          const v1::AnalysisConfig& analysis = stage.spec().analyze().analysis();
          if (analysis.chunks() > 0 && parent_spec.train().model().neighbour_overlap() == 0) {
            return absl::InvalidArgumentError(absl::StrCat(
                at, ": chunks: stage '", parent,
                "' trains a whole-plan network; chunks needs model.neighbour_overlap"));
          }
          const int64_t window = HorizonOf(parent_spec.train().train());
          if (analysis.executed_states() > 0 && analysis.executed_states() < window) {
            return absl::InvalidArgumentError(
                absl::StrCat(at, ": executed_states: ", analysis.executed_states(),
                             " is shorter than one window of stage '", parent, "' (train.horizon ",
                             window, ")"));
          }
        }
        if (stage.spec().has_sample() && parent_spec.has_train()) {
          const bool chunked = parent_spec.train().model().neighbour_overlap() > 0;
          if (chunked != (stage.spec().sample().sample().chunks() > 0)) {
            return absl::InvalidArgumentError(
                absl::StrCat(at, ": chunks: ",
                             chunked ? "stage '" + parent +
                                           "' trains a chunk network (model.neighbour_overlap); "
                                           "set chunks to the plan's number of chunks (>= 2)"
                                     : "stage '" + parent +
                                           "' trains a whole-plan network; chunks needs "
                                           "model.neighbour_overlap"));
          }
          const int64_t ta = stage.spec().sample().sample().execution_horizon();
          const int64_t future = PlannedFutureStates(parent_spec.train());
          if (ta > 0 && stage.spec().sample().sample().goal_conditioned() &&
              !ReadsGoal(parent_spec.train())) {
            return absl::InvalidArgumentError(absl::StrCat(
                at,
                ": execution_horizon: closed-loop execution of a goal-conditioned task needs "
                "a planner that reads its goal; stage '",
                parent,
                "' does not (set model.chi_unet.goal_condition: a plan window shorter than the "
                "episode cannot inpaint the goal)"));
          }
          if (ta > 0 && parent_spec.train().train().free_start() &&
              !ReadsObservations(parent_spec.train())) {
            return absl::InvalidArgumentError(absl::StrCat(
                at, ": execution_horizon: a closed-loop planner must know the present; stage '",
                parent,
                "' neither inpaints it (free_start: false) nor reads it "
                "(model.chi_unet.observation_states)"));
          }
          if (ta > future) {
            return absl::InvalidArgumentError(
                absl::StrCat(at, ": execution_horizon: ", ta, " exceeds the ", future,
                             " future states a plan of stage '", parent, "' holds"));
          }
        }
        if (checkpoint_step > 0 && parent_spec.has_train() &&
            !IsSnapshotStep(parent_spec.train().train(), checkpoint_step)) {
          const v1::TrainConfig& train = parent_spec.train().train();
          return absl::InvalidArgumentError(absl::StrCat(
              at, ": checkpoint_step: ", checkpoint_step, " is not a snapshot of stage '", parent,
              "' (train.snapshot_every ", train.snapshot_every(), ", train.steps ", train.steps(),
              train.snapshot_every() > 0 ? "" : "; set train.snapshot_every to keep snapshots",
              ")"));
        }
      }
      const JobKind kind = KindOf(stage.spec());
      if (kind == v1::JOB_KIND_TRAIN && ReadsGoal(stage.spec().train())) {
        for (const std::string& parent : stage.depends_on()) {
          const v1::JobSpec& collect = earlier[parent]->spec();
          const v1::TaskKind task = collect.collect().collect().task().kind();
          if (collect.has_collect() && task != v1::TASK_KIND_MAZE_GC &&
              task != v1::TASK_KIND_DIDACTIC) {
            return absl::InvalidArgumentError(
                at +
                ": model.chi_unet.goal_condition: needs a goal-conditioned task (maze_gc, "
                "didactic); stage '" +
                parent + "' collects one whose plans share one goal");
          }
        }
      }
      if (kind == v1::JOB_KIND_TRAIN && !parent_kinds.count(v1::JOB_KIND_COLLECT)) {
        return absl::InvalidArgumentError(at + ": after: a train stage needs a collect stage");
      }
      if ((kind == v1::JOB_KIND_SAMPLE || kind == v1::JOB_KIND_ANALYZE) &&
          !parent_kinds.count(v1::JOB_KIND_TRAIN)) {
        return absl::InvalidArgumentError(at + ": after: this stage needs a train stage");
      }
      earlier[stage.name()] = &stage;
    }
  }
  return absl::OkStatus();
}

}  // namespace stitchlab
