#include "report/summary.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "results/table.h"

namespace stitchlab::report {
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

}  // namespace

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

}  // namespace stitchlab::report
