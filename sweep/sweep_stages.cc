#include "sweep/sweep_stages.h"

#include <algorithm>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "proto/spec_validator.h"
#include "sweep/yaml_to_proto.h"

namespace stitchlab {
namespace sweep_internal {
namespace {

struct KindInfo {
  const char* name;
  v1::JobKind kind;
};
constexpr KindInfo kKinds[] = {{"collect", v1::JOB_KIND_COLLECT},
                               {"train", v1::JOB_KIND_TRAIN},
                               {"sample", v1::JOB_KIND_SAMPLE},
                               {"analyze", v1::JOB_KIND_ANALYZE},
                               {"probe", v1::JOB_KIND_PROBE}};

bool IsIdentifier(const std::string& name) {
  if (name.empty() || !(absl::ascii_isalpha(name[0]) || name[0] == '_')) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return absl::ascii_isalnum(c) || c == '_' || c == '-'; });
}

}  // namespace

const std::vector<std::string>& StageKeys() {
  static const auto* const keys =
      new std::vector<std::string>{"kind", "after", "priority", "max_attempts"};
  return *keys;
}

google::protobuf::Message* MutableConfig(v1::JobKind kind, v1::JobSpec* spec) {
  switch (kind) {
    case v1::JOB_KIND_COLLECT:
      return spec->mutable_collect()->mutable_collect();
    case v1::JOB_KIND_TRAIN:
      return spec->mutable_train();
    case v1::JOB_KIND_SAMPLE:
      return spec->mutable_sample()->mutable_sample();
    case v1::JOB_KIND_ANALYZE:
      return spec->mutable_analyze()->mutable_analysis();
    default:
      return spec->mutable_probe()->mutable_probe();
  }
}

int FindStage(const std::vector<Stage>& stages, const std::string& name) {
  for (size_t i = 0; i < stages.size(); ++i) {
    if (stages[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string StageNames(const std::vector<Stage>& stages) {
  std::vector<std::string> names;
  for (const Stage& stage : stages) names.push_back(stage.name);
  return names.empty() ? "none" : absl::StrJoin(names, ", ");
}

absl::Status ParseStages(const std::string& origin, const YAML::Node& key, const YAML::Node& node,
                         std::vector<Stage>* stages) {
  if (!node.IsMap()) {
    return SweepError(origin, key.Mark(), "stages",
                      "expected a map of stage name to stage, got " + NodeTypeName(node));
  }
  if (node.size() == 0) return SweepError(origin, key.Mark(), "stages", "needs at least one stage");
  if (node.size() > static_cast<size_t>(kMaxStagesPerTrial)) {
    return SweepError(origin, key.Mark(), "stages",
                      absl::StrCat("at most ", kMaxStagesPerTrial, " stages, got ", node.size()));
  }
  std::set<std::string> all;
  for (auto it = node.begin(); it != node.end(); ++it) all.insert(NodeText(it->first));
  for (auto it = node.begin(); it != node.end(); ++it) {
    Stage stage;
    stage.name = NodeText(it->first);
    stage.key = it->first;
    stage.body = it->second;
    const YAML::Mark mark = it->first.Mark();
    if (!it->first.IsScalar() || !IsIdentifier(stage.name)) {
      return SweepError(
          origin, mark, "stages",
          absl::StrCat("stage name '", stage.name, "' is not an identifier (letters, ",
                       "digits, _ and -, starting with a letter or _)"));
    }
    if (FindStage(*stages, stage.name) >= 0) {
      return SweepError(origin, mark, stage.name, "stage defined twice");
    }
    if (!stage.body.IsMap()) {
      return SweepError(
          origin, mark, stage.name,
          "expected a map with kind and the stage's fields, got " + NodeTypeName(stage.body));
    }
    const std::optional<YAML::Node> kind = MapLookup(stage.body, "kind");
    if (!kind) {
      return SweepError(origin, mark, stage.name + ".kind",
                        "required (collect, train, sample, analyze, probe)");
    }
    const std::string kind_name = kind->IsScalar() ? absl::AsciiStrToLower(kind->Scalar()) : "";
    for (const KindInfo& info : kKinds) {
      if (kind_name == info.name) stage.kind = info.kind;
    }
    if (stage.kind == v1::JOB_KIND_UNSPECIFIED) {
      return SweepError(origin, kind->Mark(), stage.name + ".kind",
                        absl::StrCat("unknown stage kind '", NodeText(*kind),
                                     "' (valid: collect, train, sample, analyze, probe)"));
    }
    if (const std::optional<YAML::Node> after = MapLookup(stage.body, "after")) {
      std::vector<YAML::Node> items;
      if (after->IsScalar()) items.push_back(*after);
      if (after->IsSequence()) {
        for (size_t i = 0; i < after->size(); ++i) items.push_back((*after)[i]);
      }
      if (after->IsMap()) items.push_back(*after);
      for (const YAML::Node& item : items) {
        const std::string field = stage.name + ".after";
        if (!item.IsScalar()) {
          return SweepError(origin, item.Mark(), field,
                            "expected a stage name or a list of stage names");
        }
        const std::string& parent = item.Scalar();
        if (FindStage(*stages, parent) < 0) {
          return SweepError(origin, item.Mark(), field,
                            all.count(parent) && parent != stage.name
                                ? absl::StrCat("'", parent, "' comes later; a stage can only ",
                                               "depend on earlier stages")
                                : absl::StrCat("'", parent, "' is not an earlier stage (earlier: ",
                                               StageNames(*stages), ")"));
        }
        if (std::count(stage.after.begin(), stage.after.end(), parent)) {
          return SweepError(origin, item.Mark(), field,
                            absl::StrCat("'", parent, "' listed twice"));
        }
        stage.after.push_back(parent);
      }
    }
    stages->push_back(std::move(stage));
  }
  return absl::OkStatus();
}

}  // namespace sweep_internal
}  // namespace stitchlab
