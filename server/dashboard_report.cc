#include "server/dashboard_report.h"

#include <set>

#include "absl/strings/str_cat.h"
#include "report/summary.h"
#include "report/sweep_run.h"
#include "server/dashboard_html.h"

namespace stitchlab::server {

using html::Escape;

absl::StatusOr<std::shared_ptr<const SweepReport>> ComputeSweepReport(
    report::StudyReader& reader, int64_t sweep_id, const std::string& name,
    const std::vector<v1::ResultRow>& rows, const v1::ListJobsResponse& jobs) {
  auto entry = std::make_shared<SweepReport>();
  entry->sweep_id = sweep_id;
  absl::StatusOr<report::SweepRun> run = report::GroupSweepRun(name, rows, jobs);
  if (!run.ok()) return run.status();
  entry->run = *std::move(run);
  auto keep = [&](absl::StatusOr<std::optional<report::Figure>> figure) {
    if (figure.ok() && figure->has_value()) entry->figures.push_back(**std::move(figure));
  };
  keep(report::OutcomeBars(entry->run));
  keep(report::MemorizationCurves(reader, entry->run));
  keep(report::LossCurves(reader, entry->run));
  for (auto figures : {report::DataScaling(entry->run), report::TrainingCurves(entry->run)}) {
    if (!figures.ok()) continue;
    for (report::Figure& f : *figures) entry->figures.push_back(std::move(f));
  }
  for (size_t i = 0; i < entry->run.groups.size(); ++i) {
    const int index = static_cast<int>(i);
    for (auto figure : {report::Rollouts(reader, entry->run.groups[i], index),
                        report::ReceptiveField(reader, entry->run.groups[i], index)}) {
      if (!figure.ok() || !figure->has_value()) continue;
      // "rollouts-3.png" → "3/rollouts.png"
      const std::string& figure_name = (*figure)->name;
      const std::string kind = figure_name.substr(0, figure_name.rfind('-'));
      entry->group_figures[absl::StrCat(i, "/", kind, ".png")] = std::move((*figure)->png);
    }
  }
  return std::shared_ptr<const SweepReport>(std::move(entry));
}

std::string GroupsSection(const SweepReport& entry) {
  const std::string id = absl::StrCat(entry.sweep_id);
  std::vector<std::string> headers = {"compare"};
  for (const std::string& h : report::SummaryHeaders()) headers.push_back(Escape(h));
  std::vector<std::vector<std::string>> rows;
  const std::vector<std::vector<std::string>> summary = report::SummaryRows(entry.run);
  for (size_t i = 0; i < summary.size(); ++i) {
    std::vector<std::string> row = {
        absl::StrCat("<input type=\"checkbox\" name=\"group\" value=\"", i, "\">")};
    for (const std::string& cell : summary[i]) row.push_back(Escape(cell));
    rows.push_back(std::move(row));
  }
  std::string out = absl::StrCat(
      "<h2>Configurations</h2><p class=\"muted\">Mean over seeds ± the half-width of the 95 % "
      "Student-t interval; rates of executed plans.</p><form method=\"get\" action=\"/compare\">"
      "<input type=\"hidden\" name=\"sweep\" value=\"",
      id, "\">", html::Table(headers, rows, {}, "id=\"configurations\""),
      "<p><button id=\"compare\">compare the checked configurations</button></p></form>");
  if (!entry.figures.empty()) {
    absl::StrAppend(&out, "<h2>Figures</h2><div class=\"figures\" id=\"figures\">");
    for (const report::Figure& f : entry.figures) {
      absl::StrAppend(&out, "<img alt=\"", Escape(f.name), "\" src=\"/sweeps/", id, "/figures/",
                      Escape(f.name), "\">");
    }
    absl::StrAppend(&out, "</div>");
  }
  return out;
}

absl::StatusOr<std::string> ComparePage(const SweepReport& entry, const std::vector<int>& groups,
                                        const DashboardSession& session) {
  if (groups.size() < 2) {
    return absl::InvalidArgumentError("group: check at least two configurations to compare");
  }
  const std::vector<std::vector<std::string>> summary = report::SummaryRows(entry.run);
  std::set<std::string> keys;
  for (int g : groups) {
    if (g < 0 || g >= static_cast<int>(entry.run.groups.size())) {
      return absl::InvalidArgumentError(absl::StrCat("group: ", g, " is not a configuration"));
    }
    for (const auto& [k, v] : entry.run.groups[g].params) keys.insert(k);
  }
  std::vector<std::string> headers = {""};
  for (int g : groups) headers.push_back(Escape(entry.run.groups[g].label));
  std::vector<std::vector<std::string>> rows;
  for (const std::string& key : keys) {
    std::set<std::string> distinct;
    std::vector<std::string> values;
    for (int g : groups) {
      const auto& params = entry.run.groups[g].params;
      auto it = params.find(key);
      values.push_back(it == params.end() ? "" : it->second);
      distinct.insert(values.back());
    }
    const bool differs = distinct.size() > 1;
    std::vector<std::string> row = {absl::StrCat(differs ? "<span class=\"diff\">" : "",
                                                 Escape(key), differs ? "</span>" : "")};
    for (const std::string& v : values) {
      row.push_back(differs ? absl::StrCat("<span class=\"diff\">", Escape(v), "</span>")
                            : Escape(v));
    }
    rows.push_back(std::move(row));
  }
  const std::vector<std::string> metric_names = report::SummaryHeaders();
  for (size_t m = 1; m < metric_names.size(); ++m) {
    std::vector<std::string> row = {Escape(metric_names[m])};
    for (int g : groups) row.push_back(Escape(summary[g][m]));
    rows.push_back(std::move(row));
  }
  std::vector<std::string> figures = {""};
  for (int g : groups) {
    std::string cell;
    for (const char* kind : {"rollouts", "receptive-field"}) {
      const std::string key = absl::StrCat(g, "/", kind, ".png");
      if (entry.group_figures.count(key) == 0) continue;
      absl::StrAppend(&cell, "<img style=\"max-width:420px;display:block\" alt=\"", kind,
                      "\" src=\"/sweeps/", entry.sweep_id, "/groups/", key, "\">");
    }
    figures.push_back(cell);
  }
  rows.push_back(figures);
  const std::string title = absl::StrCat("Compare: ", entry.run.name);
  return html::Page(title, "sweeps",
                    absl::StrCat("<h1>", Escape(title), "</h1><p><a href=\"/sweeps/",
                                 entry.sweep_id, "\">← sweep</a>; marked: what differs</p>",
                                 html::Table(headers, rows, {}, "id=\"compare-table\"")),
                    &session);
}

}  // namespace stitchlab::server
