#include "sweep/sweep_params.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/status_macros.h"
#include "proto/spec_validator.h"
#include "sweep/sweep_stages.h"
#include "sweep/yaml_to_proto.h"

namespace stitchlab {
namespace sweep_internal {
namespace {

using google::protobuf::Descriptor;

class ParamsParser {
 public:
  ParamsParser(const std::string& origin, SweepPlan* plan) : origin_(origin), plan_(*plan) {}

  absl::Status Parse(const Section* parameters, const Section* zip, const Section* random);

 private:
  absl::Status Error(const YAML::Mark& mark, const std::string& field,
                     const std::string& what) const {
    return SweepError(origin_, mark, field, what);
  }

  absl::Status ParseSetting(const YAML::Node& key, Setting* setting);
  absl::Status ParseParameter(const Setting& setting, const YAML::Node& spec);
  absl::Status ParseZip(const YAML::Node& node);
  absl::Status ParseRandom(const YAML::Node& key, const YAML::Node& node);

  const std::string& origin_;
  SweepPlan& plan_;
  std::set<std::string> keys_;  // every setting's key, to refuse setting one twice
  std::optional<YAML::Node> random_key_;
};

absl::Status ParamsParser::Parse(const Section* parameters, const Section* zip,
                                 const Section* random) {
  if (parameters != nullptr && !parameters->second.IsNull()) {
    const YAML::Node& node = parameters->second;
    if (!node.IsMap()) {
      return Error(parameters->first.Mark(), "parameters",
                   "expected a map of <stage>.<field path> to a parameter");
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      Setting setting;
      STITCHLAB_RETURN_IF_ERROR(ParseSetting(it->first, &setting));
      STITCHLAB_RETURN_IF_ERROR(ParseParameter(setting, it->second));
    }
  }
  if (zip != nullptr) STITCHLAB_RETURN_IF_ERROR(ParseZip(zip->second));
  if (random != nullptr) STITCHLAB_RETURN_IF_ERROR(ParseRandom(random->first, random->second));
  if (!plan_.draws.empty() && !random_key_) {
    return Error(plan_.draws[0].setting.key_node.Mark(), plan_.draws[0].setting.key,
                 "a distribution needs a top-level `random: {seed: N}`");
  }
  if (random_key_ && plan_.draws.empty()) {
    return Error(random_key_->Mark(), "random", "no parameter has a distribution");
  }

  // Axes vary in file order, the last fastest.
  std::stable_sort(plan_.axes.begin(), plan_.axes.end(), [](const Axis& a, const Axis& b) {
    return std::make_pair(a.mark.line, a.mark.column) < std::make_pair(b.mark.line, b.mark.column);
  });
  double total = static_cast<double>(plan_.count);
  for (const Axis& axis : plan_.axes) total *= static_cast<double>(axis.size);
  if (total > kMaxTrialsPerSweep) {
    const Section& section = parameters != nullptr ? *parameters : *zip;
    return Error(section.first.Mark(), parameters != nullptr ? "parameters" : "zip",
                 absl::StrCat("the sweep expands to ", total, " trials, more than the limit of ",
                              kMaxTrialsPerSweep));
  }
  return absl::OkStatus();
}

absl::Status ParamsParser::ParseSetting(const YAML::Node& key, Setting* setting) {
  setting->key = NodeText(key);
  setting->key_node = key;
  const std::string& k = setting->key;
  const size_t dot = k.find('.');
  if (!key.IsScalar() || dot == std::string::npos) {
    return Error(key.Mark(), k, "expected <stage>.<field path>");
  }
  const int stage = FindStage(plan_.stages, k.substr(0, dot));
  if (stage < 0) {
    return Error(key.Mark(), k,
                 absl::StrCat("no stage named '", k.substr(0, dot),
                              "' (stages: ", StageNames(plan_.stages), ")"));
  }
  setting->stage = static_cast<size_t>(stage);
  setting->field = SplitFieldPath(k.substr(dot + 1));
  const std::vector<std::string>& f = setting->field;
  if (f.size() == 1 && (f[0] == "kind" || f[0] == "after")) {
    return Error(key.Mark(), k, "a stage's kind and after cannot be swept");
  }
  if (!(f.size() == 1 && (f[0] == "priority" || f[0] == "max_attempts"))) {
    v1::JobSpec scratch;
    const Descriptor* type = MutableConfig(plan_.stages[stage].kind, &scratch)->GetDescriptor();
    if (auto error = CheckFieldPath(type, f)) {
      return Error(key.Mark(), k, *error);
    }
  }
  if (!keys_.insert(k).second) return Error(key.Mark(), k, "set twice in parameters or zip");
  return absl::OkStatus();
}

absl::Status ParamsParser::ParseParameter(const Setting& setting, const YAML::Node& spec) {
  const std::string& k = setting.key;
  if (!spec.IsMap()) {
    return Error(
        setting.key_node.Mark(), k,
        "expected {values: [...]}, {value: ...} or {distribution: ...}, got " + NodeTypeName(spec));
  }
  std::map<std::string, std::pair<YAML::Node, YAML::Node>> parts;
  for (auto it = spec.begin(); it != spec.end(); ++it) {
    const std::string name = NodeText(it->first);
    if (name != "values" && name != "value" && name != "distribution" && name != "min" &&
        name != "max") {
      return Error(
          it->first.Mark(), k,
          absl::StrCat("unknown key '", name, "' (valid: values, value, distribution, min, max)"));
    }
    if (!parts.emplace(name, std::make_pair(it->first, it->second)).second) {
      return Error(it->first.Mark(), k, absl::StrCat("'", name, "' set twice"));
    }
  }
  // Refuses keys that do not go with the parameter's form.
  auto only = [&](const std::set<std::string>& allowed, const std::string& form) {
    for (const auto& [name, nodes] : parts) {
      if (!allowed.count(name)) {
        return Error(nodes.first.Mark(), k, absl::StrCat("'", name, "' does not go with ", form));
      }
    }
    return absl::OkStatus();
  };
  auto list = [&](const std::string& name) -> absl::StatusOr<YAML::Node> {
    const auto& [key, value] = parts.at(name);
    if (!value.IsSequence() || value.size() == 0) {
      return Error(key.Mark(), k, absl::StrCat(name, ": expected a non-empty list"));
    }
    return value;
  };
  if (parts.count("value")) {
    STITCHLAB_RETURN_IF_ERROR(only({"value"}, "value"));
    plan_.fixed.push_back({setting, parts["value"].second});
    return absl::OkStatus();
  }
  if (!parts.count("distribution")) {
    if (!parts.count("values")) {
      return Error(setting.key_node.Mark(), k, "needs values, value or distribution");
    }
    STITCHLAB_RETURN_IF_ERROR(only({"values"}, "values (a grid axis)"));
    Axis axis;
    axis.mark = setting.key_node.Mark();
    axis.settings.push_back(setting);
    STITCHLAB_ASSIGN_OR_RETURN(YAML::Node values, list("values"));
    axis.lists.push_back(values);
    axis.size = values.size();
    plan_.axes.push_back(std::move(axis));
    return absl::OkStatus();
  }
  Draw draw;
  draw.setting = setting;
  const auto& [dist_key, dist] = parts["distribution"];
  const std::string name = dist.IsScalar() ? dist.Scalar() : NodeText(dist);
  if (name == "choice") {
    draw.distribution = Distribution::kChoice;
    STITCHLAB_RETURN_IF_ERROR(only({"distribution", "values"}, "distribution: choice"));
    if (!parts.count("values")) return Error(dist_key.Mark(), k, "choice needs values");
    STITCHLAB_ASSIGN_OR_RETURN(draw.choices, list("values"));
    plan_.draws.push_back(std::move(draw));
    return absl::OkStatus();
  }
  if (name == "uniform")
    draw.distribution = Distribution::kUniform;
  else if (name == "log_uniform")
    draw.distribution = Distribution::kLogUniform;
  else if (name == "int_uniform")
    draw.distribution = Distribution::kIntUniform;
  else {
    return Error(dist.Mark(), k,
                 absl::StrCat("unknown distribution '", name,
                              "' (valid: uniform, log_uniform, int_uniform, choice)"));
  }
  STITCHLAB_RETURN_IF_ERROR(only({"distribution", "min", "max"}, "distribution: " + name));
  if (!parts.count("min") || !parts.count("max")) {
    return Error(dist_key.Mark(), k, name + " needs min and max");
  }
  const auto& [min_key, min] = parts["min"];
  const auto& [max_key, max] = parts["max"];
  std::optional<std::string> error;
  if (draw.distribution == Distribution::kIntUniform) {
    if ((error = YamlToInt64(min, INT64_MIN, INT64_MAX, &draw.int_min))) {
      return Error(min.Mark(), k, "min: " + *error);
    }
    if ((error = YamlToInt64(max, INT64_MIN, INT64_MAX, &draw.int_max))) {
      return Error(max.Mark(), k, "max: " + *error);
    }
    if (draw.int_max < draw.int_min) return Error(max.Mark(), k, "max must be >= min");
  } else {
    if ((error = YamlToDouble(min, &draw.min)) || !std::isfinite(draw.min)) {
      return Error(min.Mark(), k, "min: " + error.value_or("must be finite"));
    }
    if ((error = YamlToDouble(max, &draw.max)) || !std::isfinite(draw.max)) {
      return Error(max.Mark(), k, "max: " + error.value_or("must be finite"));
    }
    if (draw.max < draw.min) return Error(max.Mark(), k, "max must be >= min");
    if (draw.distribution == Distribution::kLogUniform && draw.min <= 0) {
      return Error(min.Mark(), k, "min: must be > 0 for log_uniform");
    }
  }
  plan_.draws.push_back(std::move(draw));
  return absl::OkStatus();
}

absl::Status ParamsParser::ParseZip(const YAML::Node& node) {
  if (node.IsNull()) return absl::OkStatus();
  if (!node.IsSequence()) {
    return Error(node.Mark(), "zip", "expected a list of maps of <stage>.<field path> to a list");
  }
  for (size_t g = 0; g < node.size(); ++g) {
    const YAML::Node& group = node[g];
    const std::string field = absl::StrCat("zip[", g, "]");
    if (!group.IsMap() || group.size() == 0) {
      return Error(group.Mark(), field, "expected a map of <stage>.<field path> to a list");
    }
    Axis axis;
    axis.mark = group.Mark();
    std::vector<std::string> lengths;
    for (auto it = group.begin(); it != group.end(); ++it) {
      Setting setting;
      STITCHLAB_RETURN_IF_ERROR(ParseSetting(it->first, &setting));
      if (!it->second.IsSequence() || it->second.size() == 0) {
        return Error(it->first.Mark(), setting.key, "expected a non-empty list");
      }
      lengths.push_back(absl::StrCat(setting.key, ": ", it->second.size()));
      if (!axis.lists.empty() && it->second.size() != axis.size) axis.size = 0;
      if (axis.lists.empty()) axis.size = it->second.size();
      axis.settings.push_back(std::move(setting));
      axis.lists.push_back(it->second);
    }
    if (axis.size == 0) {
      return Error(group.Mark(), field,
                   "lists must have equal lengths, got " + absl::StrJoin(lengths, ", "));
    }
    plan_.axes.push_back(std::move(axis));
  }
  return absl::OkStatus();
}

absl::Status ParamsParser::ParseRandom(const YAML::Node& key, const YAML::Node& node) {
  if (!node.IsMap()) return Error(key.Mark(), "random", "expected {seed: N, count: M}");
  random_key_ = key;
  bool has_seed = false;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string name = NodeText(it->first);
    std::optional<std::string> error;
    if (name == "seed") {
      has_seed = true;
      error = YamlToUint64(it->second, &plan_.seed);
    } else if (name == "count") {
      error = YamlToInt64(it->second, 1, kMaxTrialsPerSweep, &plan_.count);
    } else {
      return Error(it->first.Mark(), "random." + name, "unknown key (valid: seed, count)");
    }
    if (error) return Error(it->second.Mark(), "random." + name, *error);
  }
  if (!has_seed) return Error(key.Mark(), "random.seed", "required");
  return absl::OkStatus();
}

}  // namespace

absl::Status ParseSweepParams(const std::string& origin, const Section* parameters,
                              const Section* zip, const Section* random, SweepPlan* plan) {
  return ParamsParser(origin, plan).Parse(parameters, zip, random);
}

}  // namespace sweep_internal
}  // namespace stitchlab
