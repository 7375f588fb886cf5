#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/charts.h"
#include "client/cli_context.h"
#include "client/report_data.h"

// The figures of `stitchlab report`. Each writes one PNG under `dir` and returns its file name
// (relative to dir), or an empty name when the sweep has nothing to show for it.
namespace stitchlab::client {

// Completion, novelty, novel-and-complete and success per group (a bar per group), with the
// 95 % Student-t interval over seeds where a group has several; a one-seed group's bar has no
// whisker, and its legend entry or the title says "1 seed". Empty when no group has them.
BarChart OutcomeBarChart(const SweepRun& run);
absl::StatusOr<std::string> WriteOutcomeBars(const SweepRun& run, const std::string& dir);
// Unique novel-and-complete outcomes vs samples drawn (series "memorization"), mean per group.
absl::StatusOr<std::string> WriteMemorizationCurves(const CliContext& cli, const SweepRun& run,
                                                    const std::string& dir);
// Training loss per group (the first seed's train job).
absl::StatusOr<std::string> WriteLossCurves(const CliContext& cli, const SweepRun& run,
                                            const std::string& dir);
// One line per group of the parameters other than collect.count: a job kind's result value
// `key` (mean and 95 % interval over seeds) against collect.count, in increasing order of
// count. Lines with fewer than two sizes are left out; empty when the sweep does not vary
// collect.count.
std::vector<Series> SeriesVsData(const SweepRun& run, v1::JobKind kind, const std::string& key);
// The data-scaling figures: novelty, novel-and-complete, completion and locality against
// collect.count. Returns the names of those written (none when collect.count does not vary).
absl::StatusOr<std::vector<std::string>> WriteDataScaling(const SweepRun& run,
                                                          const std::string& dir);
// The receptive-field heat map of a group's first analyzed trial (the analyze job's PNG).
// ReceptiveFieldCaption names what that job differentiated (its spec's gradient_of): the
// clean estimate x̂0 or the sampler step x_next, at the plan's centre, by the noisy plan x_t.
absl::StatusOr<std::string> WriteReceptiveField(const CliContext& cli, const TrialGroup& group,
                                                int group_index, const std::string& dir);
std::string ReceptiveFieldCaption(const TrialGroup& group);
// The executed rollouts of a group's first sampled trial drawn on the task (the sample job's
// figure, coloured by outcome: novel and complete, memorized or incomplete, failed).
absl::StatusOr<std::string> WriteRollouts(const CliContext& cli, const TrialGroup& group,
                                          int group_index, const std::string& dir);

}  // namespace stitchlab::client
