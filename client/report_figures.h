#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "client/cli_context.h"
#include "client/report_data.h"

// The figures of `stitchlab report`. Each writes one PNG under `dir` and returns its file name
// (relative to dir), or an empty name when the sweep has nothing to show for it.
namespace stitchlab::client {

// Completion, novelty, novel-and-complete and success per group, with 95 % intervals over seeds.
absl::StatusOr<std::string> WriteOutcomeBars(const SweepRun& run, const std::string& dir);
// Unique novel-and-complete outcomes vs samples drawn (series "memorization"), mean per group.
absl::StatusOr<std::string> WriteMemorizationCurves(const CliContext& cli, const SweepRun& run,
                                                    const std::string& dir);
// Training loss per group (the first seed's train job).
absl::StatusOr<std::string> WriteLossCurves(const CliContext& cli, const SweepRun& run,
                                            const std::string& dir);
// The locality integral against collect.count, one line per group of the other parameters;
// empty when the sweep does not vary collect.count.
absl::StatusOr<std::string> WriteLocalityVsData(const SweepRun& run, const std::string& dir);
// The receptive-field heat map of a group's first analyzed trial (the analyze job's PNG).
absl::StatusOr<std::string> WriteReceptiveField(const CliContext& cli, const TrialGroup& group,
                                                int group_index, const std::string& dir);
// The executed rollouts of a group's first sampled trial drawn on the task (the sample job's
// figure, coloured by outcome: novel and complete, memorized or incomplete, failed).
absl::StatusOr<std::string> WriteRollouts(const CliContext& cli, const TrialGroup& group,
                                          int group_index, const std::string& dir);

}  // namespace stitchlab::client
