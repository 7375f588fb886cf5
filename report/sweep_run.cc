#include "report/sweep_run.h"

#include <algorithm>
#include <regex>
#include <set>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "yaml-cpp/yaml.h"

namespace stitchlab::report {

const StageRun* TrialRun::Find(v1::JobKind kind) const {
  auto it = stages.find(kind);
  return it == stages.end() ? nullptr : &it->second;
}

metrics::MeanInterval TrialGroup::Value(v1::JobKind kind, const std::string& key) const {
  std::vector<double> values;
  for (const TrialRun& trial : trials) {
    const StageRun* run = trial.Find(kind);
    if (run == nullptr || run->state != v1::JOB_STATE_SUCCEEDED) continue;
    auto it = run->values.find(key);
    if (it != run->values.end()) values.push_back(it->second);
  }
  if (values.empty()) return {};
  absl::StatusOr<metrics::MeanInterval> interval = metrics::MeanWithConfidence95(values);
  return interval.ok() ? *interval : metrics::MeanInterval{};
}

bool IsSeedParameter(const std::string& key) {
  return key == "seed" || absl::EndsWith(key, ".seed");
}

bool IsSchedulingParameter(const std::string& key) {
  const std::vector<std::string> path = absl::StrSplit(key, '.');
  return path.size() == 2 && (path[1] == "priority" || path[1] == "max_attempts");
}

std::string GroupLabel(const std::map<std::string, std::string>& params,
                       const std::vector<std::string>& skip) {
  static const std::regex kArchitecture(R"(architecture:\s*([A-Za-z_]+))");
  std::vector<std::string> parts;
  for (const auto& [key, value] : params) {
    if (IsSeedParameter(key) || IsSchedulingParameter(key) ||
        std::count(skip.begin(), skip.end(), key) > 0) {
      continue;
    }
    std::smatch match;
    if (absl::EndsWith(key, "architecture")) {
      parts.push_back(value);
    } else if (std::regex_search(value, match, kArchitecture)) {
      parts.push_back(match[1]);
    } else {
      const std::vector<std::string> path = absl::StrSplit(key, '.');
      parts.push_back(absl::StrCat(path.back(), "=", value));
    }
  }
  return parts.empty() ? "default" : absl::StrJoin(parts, ", ");
}

namespace {

// "leaf path" → scalar for every scalar under a parameter value that parses as a YAML map
// ("{architecture: eqnet, eqnet: {channels: 64}}" → eqnet.channels = 64, ...).
void CollectLeaves(const YAML::Node& node, const std::string& path,
                   std::map<std::string, std::string>& leaves) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      const std::string key = entry.first.as<std::string>();
      CollectLeaves(entry.second, path.empty() ? key : absl::StrCat(path, ".", key), leaves);
    }
  } else if (node.IsScalar()) {
    leaves[path] = node.as<std::string>();
  }
}

std::map<std::string, std::string> MapLeaves(const std::map<std::string, std::string>& params) {
  std::map<std::string, std::string> leaves;
  for (const auto& [key, value] : params) {
    try {
      const YAML::Node node = YAML::Load(value);
      if (node.IsMap()) CollectLeaves(node, key, leaves);
    } catch (const YAML::Exception&) {
      // Not YAML: a plain value, which GroupLabel already shows.
    }
  }
  return leaves;
}

}  // namespace

void DistinguishLabels(std::vector<std::string>& labels,
                       const std::vector<std::map<std::string, std::string>>& params) {
  std::map<std::string, std::vector<size_t>> by_label;
  for (size_t i = 0; i < labels.size(); ++i) by_label[labels[i]].push_back(i);
  for (auto& [label, same] : by_label) {
    if (same.size() < 2) continue;
    std::vector<std::map<std::string, std::string>> leaves;
    std::set<std::string> keys;
    for (const size_t i : same) {
      leaves.push_back(MapLeaves(params[i]));
      for (const auto& [key, value] : leaves.back()) keys.insert(key);
    }
    for (size_t i = 0; i < same.size(); ++i) {
      for (const std::string& key : keys) {
        const auto mine = leaves[i].find(key);
        if (mine == leaves[i].end()) continue;
        const bool differs = std::any_of(leaves.begin(), leaves.end(), [&](const auto& other) {
          const auto it = other.find(key);
          return it == other.end() || it->second != mine->second;
        });
        if (!differs) continue;
        const std::vector<std::string> path = absl::StrSplit(key, '.');
        absl::StrAppend(&labels[same[i]], ", ", path.back(), "=", mine->second);
      }
    }
  }
}

void DistinguishGroupLabels(std::vector<TrialGroup>& groups) {
  std::vector<std::string> labels;
  std::vector<std::map<std::string, std::string>> params;
  for (const TrialGroup& group : groups) {
    labels.push_back(group.label);
    params.push_back(group.params);
  }
  DistinguishLabels(labels, params);
  for (size_t i = 0; i < groups.size(); ++i) groups[i].label = labels[i];
}

absl::StatusOr<SweepRun> LoadSweepRun(StudyReader& reader, const std::string& sweep) {
  absl::StatusOr<v1::QueryResultsResponse> results = reader.Results(sweep);
  if (!results.ok()) return results.status();
  absl::StatusOr<v1::ListJobsResponse> jobs = reader.Jobs(sweep);
  if (!jobs.ok()) return jobs.status();
  const std::vector<v1::ResultRow> rows(results->rows().begin(), results->rows().end());
  return GroupSweepRun(sweep, rows, *jobs);
}

absl::StatusOr<SweepRun> GroupSweepRun(const std::string& sweep,
                                       const std::vector<v1::ResultRow>& rows,
                                       const v1::ListJobsResponse& listed) {
  std::map<std::string, const v1::Job*> jobs;
  for (const v1::Job& job : listed.jobs()) jobs.emplace(job.id(), &job);
  SweepRun run;
  run.name = sweep;
  std::map<int, TrialRun> trials;
  for (const v1::ResultRow& row : rows) {
    TrialRun& trial = trials[row.trial_index()];
    trial.index = row.trial_index();
    trial.params.insert(row.params().begin(), row.params().end());
    auto found = jobs.find(row.job_id());
    if (found == jobs.end()) {
      return absl::NotFoundError(absl::StrCat("job ", row.job_id(), " of sweep ", sweep,
                                              ": in its results but not among its jobs"));
    }
    const v1::Job& job = *found->second;
    if (job.state() != v1::JOB_STATE_SUCCEEDED) ++run.unfinished_jobs;
    if (trial.stages.count(job.kind()) > 0) continue;
    StageRun& stage = trial.stages[job.kind()];
    stage.stage = row.stage();
    stage.job_id = job.id();
    stage.state = job.state();
    stage.values.insert(row.values().begin(), row.values().end());
    stage.outputs.insert(job.outputs().begin(), job.outputs().end());
    stage.spec = job.spec();
  }
  for (auto& [index, trial] : trials) {
    std::map<std::string, std::string> key;
    for (const auto& [k, v] : trial.params) {
      if (!IsSeedParameter(k) && !IsSchedulingParameter(k)) key[k] = v;
    }
    auto group = std::find_if(run.groups.begin(), run.groups.end(),
                              [&](const TrialGroup& g) { return g.params == key; });
    if (group == run.groups.end()) {
      group = run.groups.insert(run.groups.end(), TrialGroup{GroupLabel(key), key, {}});
    }
    group->trials.push_back(std::move(trial));
    ++run.trials;
  }
  DistinguishGroupLabels(run.groups);
  return run;
}

absl::StatusOr<std::vector<std::pair<int64_t, double>>> LoadSeries(StudyReader& reader,
                                                                   const std::string& job_id,
                                                                   const std::string& key) {
  absl::StatusOr<v1::GetMetricsResponse> response = reader.Metrics(job_id, key);
  if (!response.ok()) return response.status();
  std::vector<std::pair<int64_t, double>> series;
  for (const v1::MetricPoint& p : response->points()) series.emplace_back(p.step(), p.value());
  std::sort(series.begin(), series.end());
  return series;
}

}  // namespace stitchlab::report
