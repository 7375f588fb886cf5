#include "sweep/sweep_expand.h"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "proto/spec_validator.h"
#include "sweep/sweep_draws.h"
#include "sweep/sweep_stages.h"
#include "sweep/yaml_to_proto.h"
#include "yaml-cpp/yaml.h"

namespace stitchlab {
namespace sweep_internal {
namespace {

std::string Join(const std::string& stage, const std::string& field) {
  return field.empty() ? stage : absl::StrCat(stage, ".", field);
}

// A value applied to one trial: `value` replaces the setting's field, `where` locates it.
struct Override {
  const Setting* setting;
  YAML::Node value;
  YAML::Node where;
};

// ValidateSweepSpec's "trial N, stage S: FIELD: what", split up (FIELD may be empty).
struct PipelineError {
  std::string trial, stage, field, what;
};

std::optional<PipelineError> SplitPipelineError(const std::string& message) {
  const size_t stage_at = message.find(", stage ");
  if (message.rfind("trial ", 0) != 0 || stage_at == std::string::npos) return std::nullopt;
  const size_t colon = message.find(": ", stage_at);
  if (colon == std::string::npos) return std::nullopt;
  PipelineError e;
  e.trial = message.substr(6, stage_at - 6);
  e.stage = message.substr(stage_at + 8, colon - stage_at - 8);
  e.what = message.substr(colon + 2);
  if (const size_t c = e.what.find(": "); c != std::string::npos) {
    e.field = e.what.substr(0, c);
    e.what = e.what.substr(c + 2);
  }
  return e;
}

class Expander {
 public:
  Expander(const std::string& origin, const SweepPlan& plan) : origin_(origin), plan_(plan) {}

  absl::Status Expand(v1::SweepSpec* spec) const;
  absl::Status CheckPipeline(const v1::SweepSpec& spec) const;

 private:
  absl::Status Error(const YAML::Mark& mark, const std::string& field,
                     const std::string& what) const {
    return SweepError(origin_, mark, field, what);
  }

  absl::Status BuildStage(const Stage& stage, const std::vector<const Override*>& overrides,
                          const std::string& suffix, v1::StageSpec* out) const;

  const std::string& origin_;
  const SweepPlan& plan_;
};

absl::Status Expander::Expand(v1::SweepSpec* spec) const {
  size_t grid = 1;
  for (const Axis& axis : plan_.axes) grid *= axis.size;
  const bool several = grid * plan_.count > 1;
  std::mt19937_64 rng(plan_.seed);
  std::vector<size_t> pick(plan_.axes.size());
  std::vector<Override> overrides;
  int index = 0;
  for (size_t point = 0; point < grid; ++point) {
    size_t rest = point;
    for (size_t a = plan_.axes.size(); a-- > 0;) {
      pick[a] = rest % plan_.axes[a].size;
      rest /= plan_.axes[a].size;
    }
    for (int64_t repeat = 0; repeat < plan_.count; ++repeat, ++index) {
      v1::TrialSpec* trial = spec->add_trials();
      trial->set_index(index);
      auto& params = *trial->mutable_params();
      overrides.clear();
      for (size_t a = 0; a < plan_.axes.size(); ++a) {
        for (size_t k = 0; k < plan_.axes[a].settings.size(); ++k) {
          const YAML::Node& list = plan_.axes[a].lists[k];
          const YAML::Node item = list[pick[a]];
          overrides.push_back({&plan_.axes[a].settings[k], item, item});
          params[plan_.axes[a].settings[k].key] = NodeText(item);
        }
      }
      for (const Fixed& fixed : plan_.fixed)
        overrides.push_back({&fixed.setting, fixed.value, fixed.value});
      for (size_t d = 0; d < plan_.draws.size(); ++d) {
        // A fresh Drawn each time: assigning to a bound YAML::Node rebinds the node it aliases.
        const Drawn drawn = DrawValue(plan_.draws[d], rng);
        overrides.push_back({&plan_.draws[d].setting, drawn.value, drawn.where});
        params[plan_.draws[d].setting.key] = drawn.text;
      }
      const std::string suffix = several ? absl::StrCat(" (trial ", index, ")") : "";
      for (size_t s = 0; s < plan_.stages.size(); ++s) {
        std::vector<const Override*> mine;
        for (const Override& o : overrides) {
          if (o.setting->stage == s) mine.push_back(&o);
        }
        // Shallower paths first, so a deeper setting inside a replaced map wins.
        std::stable_sort(mine.begin(), mine.end(), [](const Override* a, const Override* b) {
          return a->setting->field.size() < b->setting->field.size();
        });
        STITCHLAB_RETURN_IF_ERROR(BuildStage(plan_.stages[s], mine, suffix, trial->add_stages()));
      }
    }
  }
  return absl::OkStatus();
}

absl::Status Expander::BuildStage(const Stage& stage, const std::vector<const Override*>& overrides,
                                  const std::string& suffix, v1::StageSpec* out) const {
  // Clones carry no marks, so a field's line comes from the setting that last replaced it, or
  // else from the stage as written, or else the stage's name.
  auto mark_of = [&](const std::string& path, bool key) {
    const std::vector<std::string> segments = SplitFieldPath(path);
    const Override* best = nullptr;
    for (const Override* o : overrides) {
      const std::vector<std::string>& f = o->setting->field;
      if (f.size() <= segments.size() && std::equal(f.begin(), f.end(), segments.begin()) &&
          (best == nullptr || f.size() >= best->setting->field.size())) {
        best = o;
      }
    }
    if (best != nullptr) {
      const std::vector<std::string> rest(segments.begin() + best->setting->field.size(),
                                          segments.end());
      if (auto mark = FindMark(best->where, rest, key && !rest.empty())) return *mark;
      return best->where.Mark();
    }
    if (auto mark = FindMark(stage.body, segments, key)) return *mark;
    return stage.key.Mark();
  };

  YAML::Node body = YAML::Clone(stage.body);
  for (const Override* o : overrides) {
    const std::vector<std::string>& f = o->setting->field;
    YAML::Node current = body;
    for (size_t i = 0; i + 1 < f.size(); ++i) {
      YAML::Node next = current[f[i]];
      if (!next.IsDefined() || next.IsNull()) {
        current[f[i]] = YAML::Node(YAML::NodeType::Map);
        next.reset(current[f[i]]);
      } else if (!next.IsMap()) {
        const std::string path = JoinFieldPath({f.begin(), f.begin() + i + 1});
        return Error(mark_of(path, false), Join(stage.name, path),
                     absl::StrCat("expected a map (", o->setting->key, " sets a field in it), got ",
                                  NodeTypeName(next), suffix));
      }
      current.reset(next);
    }
    current[f.back()] = YAML::Clone(o->value);
  }

  out->set_name(stage.name);
  for (const std::string& parent : stage.after) out->add_depends_on(parent);
  for (const char* name : {"priority", "max_attempts"}) {
    if (const std::optional<YAML::Node> value = MapLookup(body, name)) {
      if (auto error =
              ScalarToField(*value, v1::StageSpec::descriptor()->FindFieldByName(name), out)) {
        return Error(mark_of(name, false), Join(stage.name, name), *error + suffix);
      }
    }
  }
  if (out->priority() != 0 || out->max_attempts() != 0) {
    // The validator's limits on these, checked here where a swept value's line is known.
    v1::SweepSpec alone;
    alone.set_name("stage");
    v1::StageSpec* copy = alone.add_trials()->add_stages();
    copy->set_name(stage.name);
    copy->set_priority(out->priority());
    copy->set_max_attempts(out->max_attempts());
    copy->mutable_spec()->mutable_probe();
    const absl::Status status = ValidateSweepSpec(alone);
    if (!status.ok()) {
      const std::optional<PipelineError> e = SplitPipelineError(std::string(status.message()));
      if (!e || e->field.empty()) {
        return Error(stage.key.Mark(), stage.name,
                     (e ? e->what : std::string(status.message())) + suffix);
      }
      return Error(mark_of(e->field, false), Join(stage.name, e->field), e->what + suffix);
    }
  }
  if (auto error =
          YamlToMessage(body, StageKeys(), MutableConfig(stage.kind, out->mutable_spec()))) {
    return Error(mark_of(error->field, error->at_key), Join(stage.name, error->field),
                 error->message + suffix);
  }
  if (auto error = ValidateJobSpec(out->spec())) {
    return Error(mark_of(error->field, false), Join(stage.name, error->field),
                 error->message + suffix);
  }
  return absl::OkStatus();
}

absl::Status Expander::CheckPipeline(const v1::SweepSpec& spec) const {
  const absl::Status status = ValidateSweepSpec(spec);
  if (status.ok()) return status;
  // "trial N, stage S: FIELD: what" becomes "FILE:LINE:COL: S.FIELD: what (trial N)".
  const std::string message(status.message());
  const std::optional<PipelineError> e = SplitPipelineError(message);
  const int stage = e ? FindStage(plan_.stages, e->stage) : -1;
  if (stage < 0) return Error(YAML::Mark::null_mark(), "", message);
  const Stage& s = plan_.stages[stage];
  const std::optional<YAML::Mark> mark = FindMark(s.body, SplitFieldPath(e->field), false);
  return Error(e->field.empty() || !mark ? s.key.Mark() : *mark, Join(s.name, e->field),
               e->what + (spec.trials_size() > 1 ? absl::StrCat(" (trial ", e->trial, ")") : ""));
}

}  // namespace

absl::Status ExpandTrials(const std::string& origin, const SweepPlan& plan, v1::SweepSpec* spec) {
  return Expander(origin, plan).Expand(spec);
}

absl::Status CheckPipeline(const std::string& origin, const SweepPlan& plan,
                           const v1::SweepSpec& spec) {
  return Expander(origin, plan).CheckPipeline(spec);
}

}  // namespace sweep_internal
}  // namespace stitchlab
