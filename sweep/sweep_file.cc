// The entry points of the sweep-file parser: reads the YAML, splits it into its top-level sections
// and runs the parts that own them (see sweep/sweep_plan.h), then describes the result.

#include "sweep/sweep_file.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "common/status_macros.h"
#include "proto/job_key.h"
#include "proto/names.h"
#include "proto/spec_validator.h"
#include "sweep/sweep_expand.h"
#include "sweep/sweep_params.h"
#include "sweep/sweep_plan.h"
#include "sweep/sweep_stages.h"
#include "sweep/yaml_to_proto.h"
#include "yaml-cpp/yaml.h"

namespace stitchlab {
namespace {

using sweep_internal::Section;
using sweep_internal::SweepPlan;

bool IsSection(const std::string& key) {
  return key == "name" || key == "stages" || key == "parameters" || key == "zip" || key == "random";
}

class Parser {
 public:
  Parser(const std::string& text, const std::string& origin,
         const std::vector<SweepOverride>& overrides)
      : text_(text), origin_(origin), overrides_(overrides) {}

  absl::StatusOr<v1::SweepSpec> Run() {
    YAML::Node root;
    try {
      root = YAML::Load(text_);
    } catch (const YAML::ParserException& e) {
      return Error(e.mark, "", "malformed YAML: " + e.msg);
    }
    try {
      STITCHLAB_RETURN_IF_ERROR(ApplyOverrides(overrides_, root));
      return Parse(root);
    } catch (const YAML::Exception& e) {
      return Error(e.mark, "", "YAML error: " + e.msg);
    }
  }

 private:
  absl::Status Error(const YAML::Mark& mark, const std::string& field,
                     const std::string& what) const {
    return sweep_internal::SweepError(origin_, mark, field, what);
  }

  absl::StatusOr<v1::SweepSpec> Parse(const YAML::Node& root);

  const std::string& text_;
  const std::string& origin_;
  const std::vector<SweepOverride>& overrides_;
};

absl::StatusOr<v1::SweepSpec> Parser::Parse(const YAML::Node& root) {
  const YAML::Mark top;  // line 1, column 1
  if (!root.IsMap()) {
    return Error(top, "", "a sweep file is a map with name and stages, got " + NodeTypeName(root));
  }
  std::map<std::string, Section> sections;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string name = NodeText(it->first);
    if (!IsSection(name)) {
      return Error(it->first.Mark(), name,
                   "unknown top-level key (valid: name, stages, parameters, zip, random)");
    }
    if (!sections.emplace(name, std::make_pair(it->first, it->second)).second) {
      return Error(it->first.Mark(), name, "set twice");
    }
  }
  // The section called `name`, or nullptr when the file lacks it.
  auto section = [&sections](const std::string& name) -> const Section* {
    auto it = sections.find(name);
    return it == sections.end() ? nullptr : &it->second;
  };
  const Section* name = section("name");
  if (name == nullptr) return Error(top, "name", "required");
  const YAML::Node& name_value = name->second;
  if (!name_value.IsScalar() || name_value.Scalar().empty()) {
    return Error(name->first.Mark(), "name", "must be a non-empty string");
  }
  const Section* stages = section("stages");
  if (stages == nullptr) return Error(top, "stages", "required");

  SweepPlan plan;
  STITCHLAB_RETURN_IF_ERROR(
      sweep_internal::ParseStages(origin_, stages->first, stages->second, &plan.stages));
  STITCHLAB_RETURN_IF_ERROR(sweep_internal::ParseSweepParams(
      origin_, section("parameters"), section("zip"), section("random"), &plan));

  v1::SweepSpec spec;
  spec.set_name(name_value.Scalar());
  spec.set_source(text_);
  spec.set_source_path(origin_);
  for (const SweepOverride& override : overrides_) spec.add_overrides(override.text);
  STITCHLAB_RETURN_IF_ERROR(sweep_internal::ExpandTrials(origin_, plan, &spec));
  STITCHLAB_RETURN_IF_ERROR(sweep_internal::CheckPipeline(origin_, plan, spec));
  return spec;
}

}  // namespace

namespace {

// The offset of the first byte that does not belong to a well-formed UTF-8 sequence (no
// overlong forms, surrogates or code points past U+10FFFF), or npos.
size_t FirstInvalidUtf8(const std::string& text) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = bytes[i];
    size_t length = 0;
    unsigned char low = 0x80, high = 0xbf;  // bounds of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xc2 && c <= 0xdf) {
      length = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      length = 3;
      if (c == 0xe0) low = 0xa0;
      if (c == 0xed) high = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      length = 4;
      if (c == 0xf0) low = 0x90;
      if (c == 0xf4) high = 0x8f;
    } else {
      return i;
    }
    if (i + length > text.size()) return i;
    if (bytes[i + 1] < low || bytes[i + 1] > high) return i;
    for (size_t k = 2; k < length; ++k) {
      if (bytes[i + k] < 0x80 || bytes[i + k] > 0xbf) return i;
    }
    i += length;
  }
  return std::string::npos;
}

}  // namespace

absl::StatusOr<v1::SweepSpec> ParseSweepText(const std::string& text, const std::string& origin,
                                             const std::vector<SweepOverride>& overrides) {
  // The text travels in SweepSpec.source, a proto string: it must be UTF-8.
  if (const size_t bad = FirstInvalidUtf8(text); bad != std::string::npos) {
    const size_t line_start = text.rfind('\n', bad == 0 ? 0 : bad - 1);
    const size_t line = 1 + std::count(text.begin(), text.begin() + bad, '\n');
    const size_t column = line_start == std::string::npos || bad == 0 ? bad + 1 : bad - line_start;
    return absl::InvalidArgumentError(absl::StrFormat("%s:%d:%d: not UTF-8 text (byte 0x%02x)",
                                                      origin, line, column,
                                                      static_cast<unsigned char>(text[bad])));
  }
  return Parser(text, origin, overrides).Run();
}

absl::StatusOr<v1::SweepSpec> ParseSweepFile(const std::string& path,
                                             const std::vector<SweepOverride>& overrides) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  if (in) text << in.rdbuf();
  if (!in || in.bad()) return absl::NotFoundError(absl::StrCat(path, ": cannot read the file"));
  return ParseSweepText(text.str(), path, overrides);
}

std::string DescribeTrials(const v1::SweepSpec& spec) {
  std::string out = absl::StrCat("sweep ", spec.name(), ": ", spec.trials_size(),
                                 spec.trials_size() == 1 ? " trial\n" : " trials\n");
  for (const v1::TrialSpec& trial : spec.trials()) {
    absl::StrAppend(&out, "trial ", trial.index());
    const std::map<std::string, std::string> params(trial.params().begin(), trial.params().end());
    if (params.empty()) absl::StrAppend(&out, "  (no parameters)");
    for (const auto& [key, value] : params) absl::StrAppend(&out, "  ", key, "=", value);
    out += '\n';
    for (const StageJob& job : TrialJobs(trial)) {
      const v1::StageSpec& stage = *job.stage;
      absl::StrAppend(&out, "  ", stage.name(), " (", KindName(KindOf(stage.spec())), ")");
      if (stage.depends_on_size() > 0) {
        absl::StrAppend(&out, " after ", absl::StrJoin(stage.depends_on(), ", "));
      }
      if (stage.priority() != 0) absl::StrAppend(&out, " priority ", stage.priority());
      if (stage.max_attempts() != 0) absl::StrAppend(&out, " max_attempts ", stage.max_attempts());
      absl::StrAppend(&out, "  job ", job.id, "\n");
    }
  }
  absl::StrAppend(&out, DescribeDistinctJobs({spec}), "\n");
  return out;
}

std::string DescribeDistinctJobs(const std::vector<v1::SweepSpec>& specs) {
  std::set<std::string> seen;
  std::vector<std::pair<std::string, int>> per_kind;  // in order of first appearance
  for (const v1::SweepSpec& spec : specs) {
    for (const v1::TrialSpec& trial : spec.trials()) {
      for (const StageJob& job : TrialJobs(trial)) {
        if (!seen.insert(job.id).second) continue;
        const std::string kind = KindName(KindOf(job.stage->spec()));
        auto it = std::find_if(per_kind.begin(), per_kind.end(),
                               [&](const auto& entry) { return entry.first == kind; });
        if (it == per_kind.end()) it = per_kind.insert(per_kind.end(), {kind, 0});
        ++it->second;
      }
    }
  }
  std::vector<std::string> parts;
  for (const auto& [kind, count] : per_kind) parts.push_back(absl::StrCat(count, " ", kind));
  return absl::StrCat(seen.size(), seen.size() == 1 ? " distinct job: " : " distinct jobs: ",
                      absl::StrJoin(parts, ", "));
}

}  // namespace stitchlab
