#include "bench/planner_cases.h"

#include <functional>

#include "absl/strings/str_cat.h"
#include "sweep/sweep_file.h"
#include "worker/study/planner_config.h"

namespace stitchlab::bench {
namespace {

// The first trial of `file` whose train stage's model satisfies `pick`.
template <typename Pick>
absl::StatusOr<v1::TrialSpec> TrialOf(const std::string& dir, const std::string& file, Pick pick) {
  absl::StatusOr<v1::SweepSpec> sweep = ParseSweepFile(dir + "/" + file);
  if (!sweep.ok()) return sweep.status();
  for (const v1::TrialSpec& trial : sweep->trials()) {
    for (const v1::StageSpec& stage : trial.stages()) {
      if (stage.spec().has_train() && pick(stage.spec().train().model())) return trial;
    }
  }
  return absl::NotFoundError(absl::StrCat("bench: no matching train stage in ", file));
}

const v1::TrainSpec& TrainOf(const v1::TrialSpec& trial) {
  for (const v1::StageSpec& stage : trial.stages()) {
    if (stage.spec().has_train()) return stage.spec().train();
  }
  return v1::TrainSpec::default_instance();
}

const v1::SampleConfig& SampleOf(const v1::TrialSpec& trial) {
  for (const v1::StageSpec& stage : trial.stages()) {
    if (stage.spec().has_sample()) return stage.spec().sample().sample();
  }
  return v1::SampleConfig::default_instance();
}

PlannerCase FromSpec(std::string name, std::string key, std::string source,
                     const v1::TrainSpec& spec) {
  PlannerCase c;
  c.name = std::move(name);
  c.key = std::move(key);
  c.source = std::move(source);
  c.model = worker::ModelOptionsFrom(spec.model(), spec.diffusion());
  c.state_dim = 2;  // Maze: the point's (x, y)
  const planner::TrainOptions train = worker::TrainOptionsFrom(spec.train(), false);
  c.horizon = train.horizon;
  c.train_batch = train.batch_size;
  return c;
}

}  // namespace

absl::StatusOr<std::vector<PlannerCase>> PlannerCases(const std::string& sweeps_dir) {
  std::vector<PlannerCase> cases;
  PlannerCase unet{"U-Net 64 x(1,2,4,8)", "unet_ref", "reference size (docs/spec.md §3)"};
  unet.model.architecture = planner::Architecture::kUNet;
  PlannerCase dit{"DiT 256x8, 4 heads, E 128", "dit_ref", "reference size (docs/spec.md §3)"};
  dit.model.architecture = planner::Architecture::kDiT;
  PlannerCase eqnet{"Eq-Net 256/15/10", "eqnet_ref", "reference size (docs/spec.md §3)"};
  eqnet.model.architecture = planner::Architecture::kEqNet;
  cases = {unet, dit, eqnet};

  using v1::ModelConfig;
  const auto is = [](v1::Architecture a) {
    return [a](const ModelConfig& m) { return m.architecture() == a; };
  };
  struct Entry {
    const char *name, *key, *file;
    std::function<bool(const ModelConfig&)> pick;
    bool maze11;
  };
  const std::vector<Entry> entries = {
      {"demo Eq-Net 64/6/4", "eqnet_demo", "demo.yaml", is(v1::ARCHITECTURE_EQNET), false},
      {"demo U-Net 16 x(1,2,4,8)", "unet_study", "demo.yaml", is(v1::ARCHITECTURE_UNET), false},
      {"Fourier Eq-Net 64/6/4 K8", "eqnet_study", "fourier-features.yaml",
       [](const ModelConfig& m) {
         return m.architecture() == v1::ARCHITECTURE_EQNET && m.eqnet().fourier_features() == 8;
       },
       false},
      {"grounding Eq-Net 128/6/4", "eqnet_grounding", "eqnet-grounding-long.yaml",
       is(v1::ARCHITECTURE_EQNET), false},
      {"maze DiT 64x4", "dit_maze", "arch-compare-maze.yaml", is(v1::ARCHITECTURE_DIT), false},
      {"11x11 Eq-Net 64/6/2 H128", "eqnet_maze11", "arch-compare-maze.yaml",
       is(v1::ARCHITECTURE_EQNET), true},
      {"11x11 U-Net 16 H128", "unet_maze11", "arch-compare-maze.yaml", is(v1::ARCHITECTURE_UNET),
       true},
  };
  for (const Entry& e : entries) {
    absl::StatusOr<v1::TrialSpec> trial = TrialOf(sweeps_dir, e.file, e.pick);
    if (!trial.ok()) return trial.status();
    v1::TrainSpec spec = TrainOf(*trial);
    std::string source = e.file;
    if (e.maze11) {  // the override in arch-compare-maze.yaml's header
      spec.mutable_train()->set_horizon(128);
      if (spec.model().architecture() == v1::ARCHITECTURE_EQNET) {
        spec.mutable_model()->mutable_eqnet()->set_kernel_expansion_rate(2);
      }
      source += " + its Maze 11x11 override";
    }
    cases.push_back(FromSpec(e.name, e.key, source, spec));
  }

  PlannerCase chi{"Chi U-Net 256 x(1,2,4), E 256, H16", "chi_unet_ref",
                  "CleanDiffuser's ChiUNet1d size (docs/replanning.md)"};
  chi.model.architecture = planner::Architecture::kChiUNet;
  chi.horizon = 16;
  cases.push_back(chi);
  absl::StatusOr<v1::TrialSpec> policy =
      TrialOf(sweeps_dir, "replanning.yaml", is(v1::ARCHITECTURE_CHI_UNET));
  if (!policy.ok()) return policy.status();
  PlannerCase dp = FromSpec("Diffusion Policy Chi U-Net 32 H16", "chi_unet_dp", "replanning.yaml",
                            TrainOf(*policy));
  const v1::SampleConfig& sample = SampleOf(*policy);
  dp.sample_steps = sample.steps() > 0 ? sample.steps() : 100;
  // Maze 5×5's 500-step episode in plans of execution_horizon · skip control steps.
  const int64_t span =
      sample.execution_horizon() * worker::TrainOptionsFrom(TrainOf(*policy).train(), false).skip;
  dp.plans_per_rollout = span > 0 ? (500 + span - 1) / span : 1;
  cases.push_back(dp);
  absl::StatusOr<v1::TrialSpec> chunked =
      TrialOf(sweeps_dir, "replanning.yaml",
              [](const ModelConfig& m) { return m.neighbour_overlap() > 0; });
  if (!chunked.ok()) return chunked.status();
  PlannerCase comp = FromSpec("CompDiffuser U-Net 16 K8, 5 x 32", "compdiffuser", "replanning.yaml",
                              TrainOf(*chunked));
  const v1::SampleConfig& chunked_sample = SampleOf(*chunked);
  comp.sample_steps = chunked_sample.steps() > 0 ? chunked_sample.steps() : 100;
  comp.plans_per_rollout = chunked_sample.chunks();  // chunks denoised side by side
  cases.push_back(comp);
  return cases;
}

}  // namespace stitchlab::bench
