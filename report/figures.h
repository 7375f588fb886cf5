#pragma once

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "render/charts.h"
#include "report/study_reader.h"
#include "report/sweep_run.h"

// The figures of a sweep's report, as PNG bytes with the file name the Markdown report gives
// them: `stitchlab report` writes them under its directory, the dashboard serves them. Each is
// nullopt (or an empty list) when the sweep has nothing to show for it.
namespace stitchlab::report {

struct Figure {
  std::string name;  // e.g. "outcomes.png"
  std::string png;
};

// Completion, novelty, novel-and-complete and success per group (a bar per group), with the
// 95 % Student-t interval over seeds where a group has several; a one-seed group's bar has no
// whisker, and its legend entry or the title says "1 seed". No groups when no group has them.
render::BarChart OutcomeBarChart(const SweepRun& run);
absl::StatusOr<std::optional<Figure>> OutcomeBars(const SweepRun& run);
// Unique novel-and-complete outcomes vs samples drawn (series "memorization"), mean per group.
absl::StatusOr<std::optional<Figure>> MemorizationCurves(StudyReader& reader, const SweepRun& run);
// Training loss per group (the first seed's train job); groups that differ only in sample or
// analyze parameters share their train job and draw one line, labelled by the training params.
absl::StatusOr<std::optional<Figure>> LossCurves(StudyReader& reader, const SweepRun& run);
// One line per group of the parameters other than `parameter` (a swept numeric one, e.g.
// "collect.count"): a job kind's result value `key` (mean and 95 % interval over seeds) against
// the parameter's positive values, in increasing order. Lines with fewer than two values are left
// out; empty when the sweep does not vary the parameter.
std::vector<render::Series> SeriesVsParameter(const SweepRun& run, const std::string& parameter,
                                              v1::JobKind kind, const std::string& key);
// SeriesVsParameter of "collect.count".
std::vector<render::Series> SeriesVsData(const SweepRun& run, v1::JobKind kind,
                                         const std::string& key);
// The data-scaling figures: novelty, novel-and-complete, completion and locality against
// collect.count (none when collect.count does not vary).
absl::StatusOr<std::vector<Figure>> DataScaling(const SweepRun& run);
// The early-stopping figures: novelty, novel-and-complete and completion against the training
// steps of the sampled snapshot, sample.checkpoint_step (none when it does not vary).
absl::StatusOr<std::vector<Figure>> TrainingCurves(const SweepRun& run);
// The receptive-field heat map of a group's first analyzed trial (the analyze job's PNG).
// ReceptiveFieldCaption names what that job differentiated (its spec's gradient_of): the
// clean estimate x̂0 or the sampler step x_next, at the plan's centre, by the noisy plan x_t.
absl::StatusOr<std::optional<Figure>> ReceptiveField(StudyReader& reader, const TrialGroup& group,
                                                     int group_index);
std::string ReceptiveFieldCaption(const TrialGroup& group);
// The executed rollouts of a group's first sampled trial drawn on the task (the sample job's
// figure, coloured by outcome: novel and complete, memorized or incomplete, failed).
absl::StatusOr<std::optional<Figure>> Rollouts(StudyReader& reader, const TrialGroup& group,
                                               int group_index);

}  // namespace stitchlab::report
