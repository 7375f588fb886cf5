#include "report/figures.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace stitchlab::report {

using render::BarChart;
using render::BarGroup;
using render::LineChart;
using render::Series;
namespace {

struct Metric {
  v1::JobKind kind;
  const char* key;
  const char* label;
};
constexpr Metric kOutcomes[] = {
    {v1::JOB_KIND_SAMPLE, "completion_rate", "completion"},
    {v1::JOB_KIND_SAMPLE, "novelty_rate", "novelty"},
    {v1::JOB_KIND_SAMPLE, "novel_and_complete_rate", "novel and complete"},
    {v1::JOB_KIND_SAMPLE, "success_rate", "success"},
};

const StageRun* FirstSucceeded(const TrialGroup& group, v1::JobKind kind) {
  for (const TrialRun& trial : group.trials) {
    const StageRun* run = trial.Find(kind);
    if (run != nullptr && run->state == v1::JOB_STATE_SUCCEEDED) return run;
  }
  return nullptr;
}

absl::StatusOr<std::optional<Figure>> LineFigure(const LineChart& chart, const std::string& name) {
  if (chart.series.empty()) return std::nullopt;
  absl::StatusOr<std::string> png = render::LineChartPng(chart);
  if (!png.ok()) return png.status();
  return Figure{name, *std::move(png)};
}

}  // namespace

BarChart OutcomeBarChart(const SweepRun& run) {
  BarChart chart;
  size_t fewest = SIZE_MAX, most = 0;
  for (const TrialGroup& group : run.groups) {
    fewest = std::min(fewest, group.trials.size());
    most = std::max(most, group.trials.size());
  }
  if (most <= 1) {
    chart.title = absl::StrCat(run.name, ": outcomes of executed plans (1 seed)");
  } else if (fewest == most) {
    chart.title = absl::StrCat(run.name, ": outcomes of executed plans (mean, 95 % CI over ", most,
                               " seeds)");
  } else {
    chart.title = absl::StrCat(run.name, ": outcomes of executed plans (mean, 95 % CI over seeds)");
  }
  chart.y_label = "fraction of rollouts";
  chart.y_min = 0;
  chart.y_max = 1;
  for (const TrialGroup& group : run.groups) {
    chart.series.push_back(most > 1 && group.trials.size() == 1 ? group.label + " (1 seed)"
                                                                : group.label);
  }
  bool any = false;
  for (const Metric& metric : kOutcomes) {
    BarGroup bars;
    bars.label = metric.label;
    for (const TrialGroup& group : run.groups) {
      const metrics::MeanInterval v = group.Value(metric.kind, metric.key);
      any = any || v.n > 0;
      bars.values.push_back(v.mean);
      if (most <= 1) continue;
      // A one-seed bar's interval is empty (low = high = mean), which draws no whisker.
      const double half = v.n > 1 ? v.half_width : 0.0;
      bars.low.push_back(std::max(0.0, v.mean - half));
      bars.high.push_back(std::min(1.0, v.mean + half));
    }
    chart.groups.push_back(std::move(bars));
  }
  if (!any) chart.groups.clear();
  return chart;
}

absl::StatusOr<std::optional<Figure>> OutcomeBars(const SweepRun& run) {
  const BarChart chart = OutcomeBarChart(run);
  if (chart.groups.empty()) return std::nullopt;
  absl::StatusOr<std::string> png = render::BarChartPng(chart);
  if (!png.ok()) return png.status();
  return Figure{"outcomes.png", *std::move(png)};
}

absl::StatusOr<std::optional<Figure>> MemorizationCurves(StudyReader& reader, const SweepRun& run) {
  LineChart chart;
  chart.title = "memorization curve: distinct novel-and-complete outcomes";
  chart.x_label = "samples drawn";
  chart.y_label = "unique novel and complete (mean over seeds)";
  chart.log_x = true;
  for (const TrialGroup& group : run.groups) {
    std::map<int64_t, std::vector<double>> at;
    for (const TrialRun& trial : group.trials) {
      const StageRun* sample = trial.Find(v1::JOB_KIND_SAMPLE);
      if (sample == nullptr || sample->state != v1::JOB_STATE_SUCCEEDED) continue;
      auto series = LoadSeries(reader, sample->job_id, "memorization");
      if (!series.ok()) return series.status();
      for (const auto& [step, value] : *series) at[step].push_back(value);
    }
    if (at.empty()) continue;
    Series line;
    line.label = group.label;
    for (const auto& [step, values] : at) {
      if (step <= 0) continue;
      absl::StatusOr<metrics::MeanInterval> m = metrics::MeanWithConfidence95(values);
      if (!m.ok()) continue;
      line.x.push_back(static_cast<double>(step));
      line.y.push_back(m->mean);
      line.y_low.push_back(m->mean - m->half_width);
      line.y_high.push_back(m->mean + m->half_width);
    }
    if (!line.x.empty()) chart.series.push_back(std::move(line));
  }
  return LineFigure(chart, "memorization.png");
}

absl::StatusOr<std::optional<Figure>> LossCurves(StudyReader& reader, const SweepRun& run) {
  LineChart chart;
  chart.title = "training loss (first seed of each group)";
  chart.x_label = "optimiser step";
  chart.y_label = "loss (block mean)";
  std::set<std::string> drawn;  // groups that differ only after training share a train job
  std::vector<std::string> labels;
  std::vector<std::map<std::string, std::string>> training;  // each line's parameters
  for (const TrialGroup& group : run.groups) {
    const StageRun* train = FirstSucceeded(group, v1::JOB_KIND_TRAIN);
    if (train == nullptr || !drawn.insert(train->job_id).second) continue;
    auto series = LoadSeries(reader, train->job_id, "loss");
    if (!series.ok()) return series.status();
    std::map<std::string, std::string> params;
    for (const auto& [key, value] : group.params) {
      if (!absl::StartsWith(key, "sample.") && !absl::StartsWith(key, "analyze.")) {
        params[key] = value;
      }
    }
    Series line;
    for (const auto& [step, value] : *series) {
      if (!std::isfinite(value)) continue;
      line.x.push_back(static_cast<double>(step));
      line.y.push_back(value);
    }
    if (line.x.empty()) continue;
    labels.push_back(GroupLabel(params));
    training.push_back(std::move(params));
    chart.series.push_back(std::move(line));
  }
  DistinguishLabels(labels, training);  // two widths of one architecture: "eqnet, channels=128"
  for (size_t i = 0; i < labels.size(); ++i) chart.series[i].label = labels[i];
  return LineFigure(chart, "loss.png");
}

std::vector<Series> SeriesVsParameter(const SweepRun& run, const std::string& parameter,
                                      v1::JobKind kind, const std::string& key) {
  // A line per set of the other parameters: groups that differ only inside a model map (two
  // widths of one architecture) get the fields that tell them apart, as the table's labels do.
  std::vector<std::string> labels;
  std::vector<std::map<std::string, std::string>> others;
  for (const TrialGroup& group : run.groups) {
    std::map<std::string, std::string> rest = group.params;
    rest.erase(parameter);
    labels.push_back(GroupLabel(rest));
    others.push_back(std::move(rest));
  }
  DistinguishLabels(labels, others);
  std::map<std::string, std::vector<std::pair<double, metrics::MeanInterval>>> points;
  for (size_t i = 0; i < run.groups.size(); ++i) {
    const TrialGroup& group = run.groups[i];
    auto x_it = group.params.find(parameter);
    double x = 0;
    if (x_it == group.params.end() || !absl::SimpleAtod(x_it->second, &x)) continue;
    if (x <= 0) continue;  // 0 is a default ("final", "none"), and a log axis has no place for it
    const metrics::MeanInterval v = group.Value(kind, key);
    if (v.n == 0) continue;
    points[labels[i]].emplace_back(x, v);
  }
  std::vector<Series> lines;
  for (auto& [label, at] : points) {
    if (at.size() < 2) continue;
    // Groups come in trial order, which need not be the order of their values.
    std::sort(at.begin(), at.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    Series line;
    line.label = label;
    for (const auto& [x, v] : at) {
      line.x.push_back(x);
      line.y.push_back(v.mean);
      line.y_low.push_back(v.mean - v.half_width);
      line.y_high.push_back(v.mean + v.half_width);
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

namespace {

struct ParameterFigure {
  v1::JobKind kind;
  const char* key;
  const char* title;
  const char* y_label;
  const char* file;
  bool rate;  // a fraction: intervals are clipped to [0, 1]
};

// One line chart per entry of `figures` with a line per group against `parameter`; none for an
// entry no group has two values of.
absl::StatusOr<std::vector<Figure>> ParameterFigures(const SweepRun& run,
                                                     const std::string& parameter,
                                                     const std::string& x_label, bool log_x,
                                                     const std::vector<ParameterFigure>& figures) {
  std::vector<Figure> drawn_figures;
  for (const ParameterFigure& figure : figures) {
    LineChart chart;
    chart.title = figure.title;
    chart.x_label = x_label;
    chart.y_label = figure.y_label;
    chart.log_x = log_x;
    chart.series = SeriesVsParameter(run, parameter, figure.kind, figure.key);
    if (chart.series.empty()) continue;
    if (figure.rate) {
      for (Series& line : chart.series) {
        for (double& low : line.y_low) low = std::max(0.0, low);
        for (double& high : line.y_high) high = std::min(1.0, high);
      }
    }
    absl::StatusOr<std::optional<Figure>> drawn = LineFigure(chart, figure.file);
    if (!drawn.ok()) return drawn.status();
    drawn_figures.push_back(**std::move(drawn));
  }
  return drawn_figures;
}

}  // namespace

std::vector<Series> SeriesVsData(const SweepRun& run, v1::JobKind kind, const std::string& key) {
  return SeriesVsParameter(run, "collect.count", kind, key);
}

absl::StatusOr<std::vector<Figure>> DataScaling(const SweepRun& run) {
  return ParameterFigures(
      run, "collect.count", "demonstrations (collect.count)", /*log_x=*/true,
      {
          {v1::JOB_KIND_SAMPLE, "novelty_rate",
           "novelty vs data size (the paper's data-scaling figure)", "novel plans / executed plans",
           "novelty-vs-data.png", true},
          {v1::JOB_KIND_SAMPLE, "novel_and_complete_rate", "novel and complete vs data size",
           "novel and complete plans / executed plans", "novel-and-complete-vs-data.png", true},
          {v1::JOB_KIND_SAMPLE, "completion_rate", "completion vs data size",
           "complete plans / executed plans", "completion-vs-data.png", true},
          {v1::JOB_KIND_ANALYZE, "locality_integral",
           "locality_integral vs data size (lower = more local)",
           "sum over steps of the 50 % window / horizon", "locality-vs-data.png", false},
      });
}

absl::StatusOr<std::vector<Figure>> TrainingCurves(const SweepRun& run) {
  const std::string x_label = "optimiser steps of the sampled snapshot (sample.checkpoint_step)";
  return ParameterFigures(
      run, "sample.checkpoint_step", x_label, /*log_x=*/false,
      {
          {v1::JOB_KIND_SAMPLE, "novelty_rate",
           "novelty vs training steps (the paper's overfitting figure)",
           "novel plans / executed plans", "novelty-vs-steps.png", true},
          {v1::JOB_KIND_SAMPLE, "novel_and_complete_rate", "novel and complete vs training steps",
           "novel and complete plans / executed plans", "novel-and-complete-vs-steps.png", true},
          {v1::JOB_KIND_SAMPLE, "completion_rate", "completion vs training steps",
           "complete plans / executed plans", "completion-vs-steps.png", true},
      });
}

namespace {

// A figure a job stored as its output `output`.
absl::StatusOr<std::optional<Figure>> StoredFigure(StudyReader& reader, const TrialGroup& group,
                                                   v1::JobKind kind, const std::string& output,
                                                   const std::string& name) {
  const StageRun* run = FirstSucceeded(group, kind);
  if (run == nullptr) return std::nullopt;
  auto it = run->outputs.find(output);
  if (it == run->outputs.end()) return std::nullopt;
  absl::StatusOr<std::string> png = reader.Blob(it->second);
  if (!png.ok()) return png.status();
  return Figure{name, *std::move(png)};
}

}  // namespace

absl::StatusOr<std::optional<Figure>> ReceptiveField(StudyReader& reader, const TrialGroup& group,
                                                     int group_index) {
  return StoredFigure(reader, group, v1::JOB_KIND_ANALYZE, "receptive_field_png",
                      absl::StrCat("receptive-field-", group_index, ".png"));
}

std::string ReceptiveFieldCaption(const TrialGroup& group) {
  const StageRun* run = FirstSucceeded(group, v1::JOB_KIND_ANALYZE);
  if (run == nullptr) return "";
  const bool step =
      run->spec.analyze().analysis().gradient_of() == v1::GRADIENT_TARGET_SAMPLER_STEP;
  return absl::StrCat("Brightness: |∂", step ? "x_next" : "x̂0", "[centre]/∂x_t[j]|, the ",
                      step ? "sampler step's output" : "denoiser's clean estimate",
                      " at the plan's centre against the noisy plan (analyze job `",
                      run->job_id.substr(0, 8),
                      "`, gradient_of: ", step ? "sampler_step" : "clean_estimate", ").");
}

absl::StatusOr<std::optional<Figure>> Rollouts(StudyReader& reader, const TrialGroup& group,
                                               int group_index) {
  return StoredFigure(reader, group, v1::JOB_KIND_SAMPLE, "rollouts_png",
                      absl::StrCat("rollouts-", group_index, ".png"));
}

}  // namespace stitchlab::report
