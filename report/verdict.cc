#include "report/verdict.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace stitchlab::report {
namespace {

std::string Percent(double fraction) { return absl::StrFormat("%.1f %%", 100 * fraction); }

std::string Seeds(int n) { return n == 1 ? "1 seed" : absl::StrCat(n, " seeds"); }

std::string Line(const GroupVerdict& v) {
  const std::string numbers = absl::StrCat(
      Percent(v.completion), " of its plans complete, ", Percent(v.novelty), " novel, ",
      Percent(v.novel_and_complete), " novel and complete (", Seeds(v.seeds), ")");
  switch (v.behaviour) {
    case Behaviour::kComposed:
      return absl::StrCat(v.label, " composed: ", numbers,
                          ": paths no demonstration walked, along the corridors.");
    case Behaviour::kMemorized:
      return absl::StrCat(v.label, " memorized: ", numbers,
                          ": its complete plans follow its training paths.");
    case Behaviour::kNotGrounded:
      return absl::StrCat(v.label, " is not grounded yet: ", numbers, ": most plans cross blocks.");
    case Behaviour::kBetween:
      return absl::StrCat(v.label, " neither composed nor memorized clearly: ", numbers, ".");
    case Behaviour::kNoPlans:
      break;
  }
  return absl::StrCat(v.label, ": no sample job succeeded, so nothing was measured.");
}

}  // namespace

std::vector<GroupVerdict> Verdicts(const SweepRun& run) {
  std::vector<GroupVerdict> verdicts;
  for (const TrialGroup& group : run.groups) {
    GroupVerdict v;
    v.label = group.label;
    const metrics::MeanInterval completion = group.Value(v1::JOB_KIND_SAMPLE, "completion_rate");
    const metrics::MeanInterval novelty = group.Value(v1::JOB_KIND_SAMPLE, "novelty_rate");
    const metrics::MeanInterval both = group.Value(v1::JOB_KIND_SAMPLE, "novel_and_complete_rate");
    v.seeds = static_cast<int>(completion.n);
    if (v.seeds == 0) {
      verdicts.push_back(v);
      continue;
    }
    v.completion = completion.mean;
    v.novelty = novelty.mean;
    v.novel_and_complete = both.mean;
    if (v.novel_and_complete >= kComposedNovelAndComplete) {
      v.behaviour = Behaviour::kComposed;
    } else if (v.completion >= kMemorizedCompletion && v.novelty <= kMemorizedNovelty) {
      v.behaviour = Behaviour::kMemorized;
    } else if (v.completion < kGroundedCompletion) {
      v.behaviour = Behaviour::kNotGrounded;
    } else {
      v.behaviour = Behaviour::kBetween;
    }
    verdicts.push_back(v);
  }
  return verdicts;
}

std::string VerdictText(const std::vector<GroupVerdict>& verdicts) {
  std::vector<std::string> composed, memorized;
  std::string text;
  for (const GroupVerdict& v : verdicts) {
    absl::StrAppend(&text, Line(v), "\n");
    if (v.behaviour == Behaviour::kComposed) composed.push_back(v.label);
    if (v.behaviour == Behaviour::kMemorized) memorized.push_back(v.label);
  }
  if (!composed.empty() && !memorized.empty()) {
    absl::StrAppend(&text,
                    "So this run shows the paper's contrast: ", absl::StrJoin(composed, ", "),
                    " composed new paths from pieces of the demonstrations while ",
                    absl::StrJoin(memorized, ", "), " reproduced them.\n");
    return text;
  }
  absl::StrAppend(&text, "So this run does not show the paper's contrast: ");
  if (composed.empty() && memorized.empty()) {
    absl::StrAppend(&text, "no configuration composed (novel and complete ≥ ",
                    Percent(kComposedNovelAndComplete), ") and none memorized (complete ≥ ",
                    Percent(kMemorizedCompletion), " with novel ≤ ", Percent(kMemorizedNovelty),
                    ").\n");
  } else if (composed.empty()) {
    absl::StrAppend(&text, "no configuration composed (novel and complete ≥ ",
                    Percent(kComposedNovelAndComplete), ").\n");
  } else {
    absl::StrAppend(&text, "no configuration memorized (complete ≥ ", Percent(kMemorizedCompletion),
                    " with novel ≤ ", Percent(kMemorizedNovelty),
                    ") to set the composing one against.\n");
  }
  return text;
}

}  // namespace stitchlab::report
