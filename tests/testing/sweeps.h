#pragma once

#include <string>
#include <vector>

#include "stitchlab/v1/sweep.pb.h"

namespace stitchlab::testing {

// A probe stage; `seed` makes otherwise identical probes distinct jobs.
inline v1::StageSpec ProbeStage(const std::string& name, uint64_t seed,
                                std::vector<std::string> after = {}, int max_attempts = 0) {
  v1::StageSpec stage;
  stage.set_name(name);
  stage.mutable_spec()->mutable_probe()->mutable_probe()->set_seed(seed);
  for (auto& a : after) stage.add_depends_on(a);
  stage.set_max_attempts(max_attempts);
  return stage;
}

// A sweep of `trials` trials, each holding the given stages.
inline v1::SweepSpec Sweep(const std::string& name, const std::vector<v1::StageSpec>& stages,
                           int trials = 1) {
  v1::SweepSpec spec;
  spec.set_name(name);
  for (int t = 0; t < trials; ++t) {
    v1::TrialSpec* trial = spec.add_trials();
    trial->set_index(t);
    for (const auto& s : stages) *trial->add_stages() = s;
  }
  return spec;
}

// A sweep of `trials` trials of one probe stage "p", trial t with probe `base` at seed
// first_seed + t (so each is its own job) and the parameter p.seed saying so.
inline v1::SweepSpec SeededProbeSweep(const std::string& name, int trials,
                                      const v1::ProbeConfig& base = {}, uint64_t first_seed = 1) {
  v1::SweepSpec spec = Sweep(name, {ProbeStage("p", 0)}, trials);
  for (int t = 0; t < trials; ++t) {
    v1::ProbeConfig* probe =
        spec.mutable_trials(t)->mutable_stages(0)->mutable_spec()->mutable_probe()->mutable_probe();
    *probe = base;
    probe->set_seed(first_seed + t);
    (*spec.mutable_trials(t)->mutable_params())["p.seed"] = std::to_string(first_seed + t);
  }
  return spec;
}

}  // namespace stitchlab::testing
