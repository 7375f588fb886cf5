#include <cstdio>

#include "client/commands.h"
#include "client/npz_writer.h"
#include "proto/dataset_check.h"
#include "stitchlab/v1/dataset.pb.h"

namespace stitchlab::client {

int DatasetExport(const CliContext& cli, const std::string& digest, const std::string& out_path) {
  absl::StatusOr<std::string> bytes = cli.FetchBlob(digest);
  if (!bytes.ok()) return ReportError(bytes.status());
  absl::StatusOr<v1::Dataset> dataset =
      ParseDataset(*bytes, "blob " + digest + " (expected a collect job's dataset)");
  if (!dataset.ok()) return ReportError(dataset.status());
  if (absl::Status s = WriteDatasetNpz(*dataset, out_path); !s.ok()) return ReportError(s);
  std::printf("%s: %d trajectories, state_dim %d\n", out_path.c_str(), dataset->trajectories_size(),
              dataset->state_dim());
  return 0;
}

}  // namespace stitchlab::client
