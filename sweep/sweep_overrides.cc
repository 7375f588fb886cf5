#include "sweep/sweep_overrides.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "common/status_macros.h"

namespace stitchlab {
namespace {

// A copy of `node` built node by node, so that it carries no marks of the override's own text.
YAML::Node Unmarked(const YAML::Node& node) {
  if (node.IsMap()) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& entry : node) map[Unmarked(entry.first)] = Unmarked(entry.second);
    return map;
  }
  if (node.IsSequence()) {
    YAML::Node sequence(YAML::NodeType::Sequence);
    for (const auto& item : node) sequence.push_back(Unmarked(item));
    return sequence;
  }
  if (node.IsScalar()) {
    YAML::Node scalar(node.Scalar());
    scalar.SetTag(node.Tag());
    return scalar;
  }
  return YAML::Node(YAML::NodeType::Null);
}

// The key of `section` (parameters, whose entries are axes and random draws, or one zip group)
// that sweeps `path` or a part of it or a field within it ("train.model" for
// train.model.eqnet.depth), or "".
std::string SweptBy(const YAML::Node& section, const std::string& path) {
  if (!section.IsDefined() || !section.IsMap()) return "";
  for (const auto& entry : section) {
    if (!entry.first.IsScalar()) continue;
    const std::string& key = entry.first.Scalar();
    if (key == path || absl::StartsWith(path, key + ".") || absl::StartsWith(key, path + ".")) {
      return key;
    }
  }
  return "";
}

// Sets parts[i..] under `node`, creating maps for fields the file leaves at their defaults.
// (Recursive because assigning to a bound YAML::Node would rebind the node it aliases.)
absl::Status SetField(YAML::Node node, const std::vector<std::string>& parts, size_t i,
                      const YAML::Node& value, const std::string& where) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = value;
    return absl::OkStatus();
  }
  const YAML::Node child = node[parts[i]];
  if (!child.IsDefined() || child.IsNull()) {
    node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    return SetField(node[parts[i]], parts, i + 1, value, where);
  }
  if (!child.IsMap()) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, absl::StrJoin(parts.begin(), parts.begin() + i + 1, "."),
                     " is a value, not a map of fields"));
  }
  return SetField(child, parts, i + 1, value, where);
}

}  // namespace

absl::StatusOr<SweepOverride> ParseOverride(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos) {
    return absl::InvalidArgumentError(
        absl::StrCat("--set ", text, ": expected PATH=VALUE (e.g. train.train.steps=20000)"));
  }
  SweepOverride override;
  override.path = std::string(absl::StripAsciiWhitespace(text.substr(0, eq)));
  override.value = std::string(absl::StripAsciiWhitespace(text.substr(eq + 1)));
  override.text = absl::StrCat(override.path, "=", override.value);
  const std::vector<std::string> parts = absl::StrSplit(override.path, '.');
  for (const std::string& part : parts) {
    if (part.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--set ", text, ": PATH has an empty component"));
    }
  }
  if (override.value.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("--set ", text, ": VALUE is empty"));
  }
  try {
    (void)YAML::Load(override.value);
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("--set ", text, ": VALUE is not YAML: ", e.msg));
  }
  return override;
}

absl::StatusOr<std::vector<SweepOverride>> ParseOverrides(const std::vector<std::string>& texts) {
  std::vector<SweepOverride> overrides;
  for (const std::string& text : texts) {
    absl::StatusOr<SweepOverride> override = ParseOverride(text);
    if (!override.ok()) return override.status();
    overrides.push_back(*std::move(override));
  }
  return overrides;
}

absl::Status ApplyOverrides(const std::vector<SweepOverride>& overrides, YAML::Node& root) {
  if (overrides.empty()) return absl::OkStatus();
  if (!root.IsMap()) {
    return absl::InvalidArgumentError("--set: the sweep file is not a map of sections");
  }
  const YAML::Node& const_root = root;  // reads that must not insert keys
  for (const SweepOverride& override : overrides) {
    const std::string where = absl::StrCat("--set ", override.text, ": ");
    const YAML::Node value = Unmarked(YAML::Load(override.value));
    const std::vector<std::string> parts = absl::StrSplit(override.path, '.');
    if (parts.size() == 1 && parts[0] == "name") {
      root["name"] = value;
      continue;
    }
    if (parts[0] == "parameters") {
      if (parts.size() < 2) {
        return absl::InvalidArgumentError(
            absl::StrCat(where, "name the parameter: parameters.KEY"));
      }
      const std::string key = override.path.substr(std::string("parameters.").size());
      if (!root["parameters"].IsDefined() || root["parameters"].IsNull()) {
        root["parameters"] = YAML::Node(YAML::NodeType::Map);
      }
      YAML::Node parameters = root["parameters"];
      parameters[key] = value;
      continue;
    }
    if (parts.size() < 2) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, "PATH is name, STAGE.FIELD... or parameters.KEY (e.g. train.train.steps)"));
    }
    // Refused when an axis sweeps the path: the axis would silently win.
    if (const std::string key = SweptBy(const_root["parameters"], override.path); !key.empty()) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, "parameters sweeps ", key, "; set parameters.", key, "=VALUE to change its axis"));
    }
    const YAML::Node zip = const_root["zip"];
    if (zip.IsDefined() && zip.IsSequence()) {
      for (const auto& group : zip) {
        if (const std::string key = SweptBy(group, override.path); !key.empty()) {
          return absl::InvalidArgumentError(absl::StrCat(
              where, "a zip group sweeps ", key, "; a zip cannot be overridden, only the file"));
        }
      }
    }
    YAML::Node stages = root["stages"];
    if (!stages.IsDefined() || !stages.IsMap() || !stages[parts[0]].IsDefined()) {
      std::vector<std::string> names;
      if (stages.IsDefined() && stages.IsMap()) {
        for (const auto& entry : stages) names.push_back(entry.first.Scalar());
      }
      return absl::InvalidArgumentError(absl::StrCat(
          where, "no stage '", parts[0], "' (stages: ", absl::StrJoin(names, ", "), ")"));
    }
    STITCHLAB_RETURN_IF_ERROR(SetField(stages[parts[0]], parts, 1, value, where));
  }
  return absl::OkStatus();
}

}  // namespace stitchlab
