#include "proto/dataset_check.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace stitchlab {
namespace {

constexpr int kMaxStateDim = 64;

}  // namespace

absl::StatusOr<v1::Dataset> ParseDataset(std::string_view bytes, absl::string_view what) {
  v1::Dataset dataset;
  if (!dataset.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return absl::DataLossError(absl::StrCat(what, ": not a stitchlab.v1.Dataset (", bytes.size(),
                                            " bytes that do not parse)"));
  }
  if (absl::Status s = CheckDataset(dataset, what); !s.ok()) return s;
  return dataset;
}

absl::Status CheckDataset(const v1::Dataset& dataset, absl::string_view what) {
  const auto error = [&](const std::string& message) {
    return absl::DataLossError(absl::StrCat(what, ": ", message));
  };
  if (dataset.state_dim() < 1 || dataset.state_dim() > kMaxStateDim) {
    return error(
        absl::StrCat("state_dim: must be in [1, ", kMaxStateDim, "], got ", dataset.state_dim()));
  }
  if (dataset.primitive_universe() < 0) {
    return error(
        absl::StrCat("primitive_universe: must be >= 0, got ", dataset.primitive_universe()));
  }
  for (int t = 0; t < dataset.trajectories_size(); ++t) {
    const v1::TrajectoryRecord& record = dataset.trajectories(t);
    const std::string field = absl::StrCat("trajectories[", t, "].");
    if (record.length() < 1) {
      return error(absl::StrCat(field, "length: must be >= 1, got ", record.length()));
    }
    const int64_t expected = int64_t{record.length()} * dataset.state_dim();
    if (record.states_size() != expected) {
      return error(absl::StrCat(field, "states: ", record.states_size(),
                                " floats, expected length ", record.length(), " × state_dim ",
                                dataset.state_dim(), " = ", expected));
    }
    for (int i = 0; i < record.states_size(); ++i) {
      if (!std::isfinite(record.states(i))) {
        return error(absl::StrCat(field, "states[", i, "]: not finite"));
      }
    }
    for (int i = 0; i < record.primitives_size(); ++i) {
      const int id = record.primitives(i);
      if (id < 0 || id >= dataset.primitive_universe()) {
        return error(absl::StrCat(field, "primitives[", i, "]: ", id, " is outside [0, ",
                                  dataset.primitive_universe(), ")"));
      }
      if (i > 0 && id <= record.primitives(i - 1)) {
        return error(absl::StrCat(field, "primitives: not sorted and distinct at ", i));
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace stitchlab
