#include "client/report.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "client/report_figures.h"
#include "proto/names.h"
#include "results/table.h"

namespace stitchlab::client {
namespace {

struct Column {
  v1::JobKind kind;
  const char* key;
  const char* header;
  bool rate;  // shown as a percentage
};
constexpr Column kColumns[] = {
    {v1::JOB_KIND_SAMPLE, "completion_rate", "completion", true},
    {v1::JOB_KIND_SAMPLE, "novelty_rate", "novelty", true},
    {v1::JOB_KIND_SAMPLE, "novel_and_complete_rate", "novel&complete", true},
    {v1::JOB_KIND_SAMPLE, "unique_novel_and_complete", "unique n&c", false},
    {v1::JOB_KIND_SAMPLE, "success_rate", "success", true},
    {v1::JOB_KIND_ANALYZE, "equivariance_error", "equiv. error", false},
    {v1::JOB_KIND_ANALYZE, "locality_integral", "locality_integral", false},
    {v1::JOB_KIND_TRAIN, "final_loss", "final loss", false},
    {v1::JOB_KIND_TRAIN, "parameters", "parameters", false},
};

std::string Cell(const metrics::MeanInterval& v, bool rate) {
  if (v.n == 0) return "-";
  const double scale = rate ? 100 : 1;
  std::string text = rate ? absl::StrFormat("%.1f%%", v.mean * scale) : FormatNumber(v.mean);
  if (v.n > 1) {
    absl::StrAppend(&text, rate ? absl::StrFormat(" ± %.1f", v.half_width * scale)
                                : absl::StrCat(" ± ", FormatNumber(v.half_width)));
  }
  return text;
}

std::string MarkdownTable(const std::vector<std::string>& headers,
                          const std::vector<std::vector<std::string>>& rows) {
  std::string out = absl::StrCat("| ", absl::StrJoin(headers, " | "), " |\n|");
  for (size_t i = 0; i < headers.size(); ++i) absl::StrAppend(&out, "---|");
  absl::StrAppend(&out, "\n");
  for (const auto& row : rows) absl::StrAppend(&out, "| ", absl::StrJoin(row, " | "), " |\n");
  return out;
}

std::vector<std::string> SummaryHeaders() {
  std::vector<std::string> headers = {"model", "seeds"};
  for (const Column& c : kColumns) headers.push_back(c.header);
  return headers;
}

std::vector<std::vector<std::string>> SummaryRows(const SweepRun& run) {
  std::vector<std::vector<std::string>> rows;
  for (const TrialGroup& group : run.groups) {
    std::vector<std::string> row = {group.label, absl::StrCat(group.trials.size())};
    for (const Column& c : kColumns) row.push_back(Cell(group.Value(c.kind, c.key), c.rate));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string TrialListing(const SweepRun& run) {
  std::vector<std::vector<std::string>> rows;
  for (const TrialGroup& group : run.groups) {
    for (const TrialRun& trial : group.trials) {
      std::vector<std::string> params, states;
      for (const auto& [k, v] : trial.params) params.push_back(absl::StrCat("`", k, "=", v, "`"));
      for (const auto& [kind, stage] : trial.stages) {
        states.push_back(
            absl::StrCat(stage.stage, " ", StateName(stage.state), " `", stage.job_id, "`"));
      }
      rows.push_back({absl::StrCat(trial.index), group.label, absl::StrJoin(params, " "),
                      absl::StrJoin(states, ", ")});
    }
  }
  return MarkdownTable({"trial", "group", "parameters", "jobs"}, rows);
}

void Figure(std::string& md, const absl::StatusOr<std::string>& name, const std::string& caption) {
  if (!name.ok()) {
    absl::StrAppend(&md, "*(figure not drawn: ", name.status().message(), ")*\n\n");
  } else if (!name->empty()) {
    absl::StrAppend(&md, "![", caption, "](", *name, ")\n\n");
  }
}

}  // namespace

std::string SummaryTable(const SweepRun& run, const std::string& format) {
  Table table(SummaryHeaders());
  for (auto& row : SummaryRows(run)) table.AddRow(std::move(row));
  return table.Render(format);
}

absl::StatusOr<SweepRun> WriteReport(const CliContext& cli, const ReportOptions& options) {
  absl::StatusOr<SweepRun> run = LoadSweepRun(cli, options.sweep);
  if (!run.ok()) return run.status();
  if (run->trials == 0) {
    return absl::NotFoundError(absl::StrCat("sweep '", options.sweep, "' has no results yet"));
  }
  std::error_code error;
  std::filesystem::create_directories(options.out_dir, error);
  if (error) return absl::UnavailableError("cannot create " + options.out_dir);
  const std::string& dir = options.out_dir;

  std::string md = absl::StrCat("# Sweep `", run->name, "`\n\n");
  absl::StrAppend(&md, "Written ",
                  absl::FormatTime("%Y-%m-%d %H:%M %Z", absl::Now(), absl::LocalTimeZone()),
                  " from coordinator ", cli.channel.address, ": ", run->trials, " trials in ",
                  run->groups.size(), " configurations");
  if (run->unfinished_jobs > 0) {
    absl::StrAppend(&md, "; **", run->unfinished_jobs,
                    " jobs did not succeed** (see the trial listing)");
  }
  absl::StrAppend(&md,
                  ".\n\n## Results\n\nMean over seeds, ± the half-width of the 95 % Student-t "
                  "interval. Rates are of executed plans; novelty by the sample job's rule (the "
                  "paper's subset rule unless the sweep chose the released equality rule); "
                  "locality_integral = Σ over denoising steps of the centred window holding 50 % "
                  "of the receptive-field mass, over the horizon (lower is more local; the "
                  "analyze job's locality_fraction is its mean over steps); "
                  "equivariance error = the appendix's shifted-patch probe (0 = exact).\n\n",
                  MarkdownTable(SummaryHeaders(), SummaryRows(*run)), "\n");
  Figure(md, WriteOutcomeBars(*run, dir), "outcomes per configuration");
  absl::StrAppend(&md, "## Memorization curves\n\n");
  Figure(md, WriteMemorizationCurves(cli, *run, dir), "memorization curves");
  absl::StrAppend(&md, "## Training\n\n");
  Figure(md, WriteLossCurves(cli, *run, dir), "training loss");
  absl::StatusOr<std::vector<std::string>> scaling = WriteDataScaling(*run, dir);
  if (!scaling.ok() || !scaling->empty()) {
    absl::StrAppend(&md,
                    "## Data scaling\n\nEach configuration against its number of "
                    "demonstrations (log axis), mean over seeds with the 95 % interval.\n\n");
    if (!scaling.ok()) Figure(md, scaling.status(), "data scaling");
    for (const std::string& name : scaling.value_or(std::vector<std::string>{})) {
      Figure(md, name, name.substr(0, name.size() - 4));
    }
  }
  absl::StrAppend(&md,
                  "## Receptive fields\n\nx: denoising step from noise to clean; y: "
                  "position j in the plan; brightness: the gradient named under each figure, "
                  "normalised per step; the outlined band is the 50 % window.\n\n");
  for (size_t i = 0; i < run->groups.size(); ++i) {
    absl::StrAppend(&md, "### ", run->groups[i].label, "\n\n");
    const absl::StatusOr<std::string> figure =
        WriteReceptiveField(cli, run->groups[i], static_cast<int>(i), dir);
    Figure(md, figure, run->groups[i].label + " receptive field");
    if (figure.ok() && !figure->empty()) {
      absl::StrAppend(&md, ReceptiveFieldCaption(run->groups[i]), "\n\n");
    }
  }
  absl::StrAppend(&md,
                  "## Sampled rollouts\n\nColours as in each figure's legend: novel and complete, "
                  "memorized or incomplete, failed (dashed: killed in a block, or not at the "
                  "goal when the episode ended).\n\n");
  for (size_t i = 0; i < run->groups.size(); ++i) {
    absl::StrAppend(&md, "### ", run->groups[i].label, "\n\n");
    Figure(md, WriteRollouts(cli, run->groups[i], static_cast<int>(i), dir),
           run->groups[i].label + " rollouts");
  }
  absl::StrAppend(&md, "## Trials\n\n", TrialListing(*run));
  std::ofstream out(dir + "/report.md");
  out << md;
  if (!out) return absl::UnavailableError("cannot write " + dir + "/report.md");
  return run;
}

int Report(const CliContext& cli, const std::string& sweep, const std::string& out_dir) {
  ReportOptions options;
  options.sweep = sweep;
  options.out_dir = out_dir;
  absl::StatusOr<SweepRun> run = WriteReport(cli, options);
  if (!run.ok()) return ReportError(run.status());
  std::printf("%s\nreport: %s/report.md\n", SummaryTable(*run, cli.format).c_str(),
              out_dir.c_str());
  return 0;
}

}  // namespace stitchlab::client
