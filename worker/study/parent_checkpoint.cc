#include "worker/study/parent_checkpoint.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "proto/spec_validator.h"

namespace stitchlab::worker {

absl::StatusOr<TrainedModel> FetchParentModel(JobContext& context, int64_t checkpoint_step) {
  const std::string input = checkpoint_step > 0 ? SnapshotOutput(checkpoint_step) : "checkpoint";
  if (context.leased().inputs().count(input) == 0) {
    return absl::FailedPreconditionError(absl::StrCat(
        "checkpoint_step: the parent train job published no '", input,
        "' (its train.snapshot_every must divide ", checkpoint_step, ", or equal its steps)"));
  }
  STITCHLAB_ASSIGN_OR_RETURN(const std::string bytes, context.FetchInput(input));
  STITCHLAB_ASSIGN_OR_RETURN(TrainedModel trained, LoadTrainedModel(bytes));
  if (checkpoint_step > 0 && trained.checkpoint.step != checkpoint_step) {
    return absl::DataLossError(absl::StrCat("input '", input, "' holds step ",
                                            trained.checkpoint.step, ", not ", checkpoint_step));
  }
  return trained;
}

}  // namespace stitchlab::worker
