#include "client/report.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "client/cli_study_reader.h"
#include "proto/names.h"
#include "report/figures.h"
#include "report/summary.h"
#include "results/table.h"

namespace stitchlab::client {
namespace {

using report::SummaryHeaders;
using report::SummaryRows;
using report::SweepRun;
using report::TrialGroup;
using report::TrialRun;

std::string MarkdownTable(const std::vector<std::string>& headers,
                          const std::vector<std::vector<std::string>>& rows) {
  std::string out = absl::StrCat("| ", absl::StrJoin(headers, " | "), " |\n|");
  for (size_t i = 0; i < headers.size(); ++i) absl::StrAppend(&out, "---|");
  absl::StrAppend(&out, "\n");
  for (const auto& row : rows) absl::StrAppend(&out, "| ", absl::StrJoin(row, " | "), " |\n");
  return out;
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

// Writes `figure` under `dir` and links it from `md`; says so when it could not be drawn.
// Returns whether it was written.
bool Embed(std::string& md, const std::string& dir,
           const absl::StatusOr<std::optional<report::Figure>>& figure,
           const std::string& caption) {
  absl::Status status = figure.status();
  if (status.ok() && figure->has_value()) {
    const report::Figure& f = **figure;
    std::ofstream out(dir + "/" + f.name, std::ios::binary);
    out.write(f.png.data(), static_cast<std::streamsize>(f.png.size()));
    if (!out) status = absl::UnavailableError("cannot write " + dir + "/" + f.name);
  }
  if (!status.ok()) {
    absl::StrAppend(&md, "*(figure not drawn: ", status.message(), ")*\n\n");
    return false;
  }
  if (!figure->has_value()) return false;
  absl::StrAppend(&md, "![", caption, "](", (*figure)->name, ")\n\n");
  return true;
}

// A section of figures under `heading`, introduced by `intro`, captioned by their file names;
// nothing when there are none.
void EmbedSection(std::string& md, const std::string& dir, const std::string& heading,
                  const std::string& intro, absl::StatusOr<std::vector<report::Figure>> figures) {
  if (figures.ok() && figures->empty()) return;
  absl::StrAppend(&md, "## ", heading, "\n\n", intro, "\n\n");
  if (!figures.ok()) {
    Embed(md, dir, figures.status(), heading);
    return;
  }
  for (report::Figure& figure : *figures) {
    const std::string caption = figure.name.substr(0, figure.name.size() - 4);
    Embed(md, dir, std::optional<report::Figure>(std::move(figure)), caption);
  }
}

}  // namespace

std::string SummaryTable(const SweepRun& run, const std::string& format) {
  Table table(SummaryHeaders());
  for (auto& row : SummaryRows(run)) table.AddRow(std::move(row));
  return table.Render(format);
}

absl::StatusOr<SweepRun> WriteReport(const CliContext& cli, const ReportOptions& options) {
  CliStudyReader reader(cli);
  absl::StatusOr<SweepRun> run = LoadSweepRun(reader, options.sweep);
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
  Embed(md, dir, report::OutcomeBars(*run), "outcomes per configuration");
  absl::StrAppend(&md, "## Memorization curves\n\n");
  Embed(md, dir, report::MemorizationCurves(reader, *run), "memorization curves");
  absl::StrAppend(&md, "## Training\n\n");
  Embed(md, dir, report::LossCurves(reader, *run), "training loss");
  EmbedSection(md, dir, "Data scaling",
               "Each configuration against its number of demonstrations (log axis), mean over "
               "seeds with the 95 % interval.",
               report::DataScaling(*run));
  EmbedSection(md, dir, "Training steps",
               "Each configuration sampled from the snapshots of its train job "
               "(sample.checkpoint_step), mean over seeds with the 95 % interval: the paper's "
               "early-stopping figure.",
               report::TrainingCurves(*run));
  absl::StrAppend(&md,
                  "## Receptive fields\n\nx: denoising step from noise to clean; y: "
                  "position j in the plan; brightness: the gradient named under each figure, "
                  "normalised per step; the outlined band is the 50 % window.\n\n");
  for (size_t i = 0; i < run->groups.size(); ++i) {
    absl::StrAppend(&md, "### ", run->groups[i].label, "\n\n");
    if (Embed(md, dir, report::ReceptiveField(reader, run->groups[i], static_cast<int>(i)),
              run->groups[i].label + " receptive field")) {
      absl::StrAppend(&md, report::ReceptiveFieldCaption(run->groups[i]), "\n\n");
    }
  }
  absl::StrAppend(&md,
                  "## Sampled rollouts\n\nColours as in each figure's legend: novel and complete, "
                  "memorized or incomplete, failed (dashed: killed in a block, or not at the "
                  "goal when the episode ended).\n\n");
  for (size_t i = 0; i < run->groups.size(); ++i) {
    absl::StrAppend(&md, "### ", run->groups[i].label, "\n\n");
    Embed(md, dir, report::Rollouts(reader, run->groups[i], static_cast<int>(i)),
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
