#include "storage/result_store.h"

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "proto/job_key.h"

namespace stitchlab::storage {

absl::Status ResultStore::Put(const std::string& job_id, const v1::JobResult& result,
                              int64_t now_ms) {
  absl::Status s = db_->Prepare("INSERT INTO results (job_id, result, created_ms) VALUES (?,?,?)")
                       .Bind(1, job_id)
                       .BindBlob(2, CanonicalBytes(result))
                       .Bind(3, now_ms)
                       .Run();
  if (absl::IsAlreadyExists(s)) {
    return absl::AlreadyExistsError(absl::StrCat("job ", job_id, " already has a result"));
  }
  return s;
}

absl::StatusOr<std::optional<v1::JobResult>> ResultStore::Get(const std::string& job_id) {
  Statement query = db_->Prepare("SELECT result FROM results WHERE job_id=?");
  query.Bind(1, job_id);
  STITCHLAB_ASSIGN_OR_RETURN(bool found, query.Step());
  if (!found) return std::nullopt;
  v1::JobResult result;
  if (!result.ParseFromString(query.Blob(0))) {
    return absl::DataLossError(absl::StrCat("job ", job_id, ": stored result does not parse"));
  }
  return result;
}

absl::StatusOr<int64_t> ResultStore::Count() {
  Statement query = db_->Prepare("SELECT COUNT(*) FROM results");
  STITCHLAB_RETURN_IF_ERROR(query.Step().status());
  return query.Int(0);
}

}  // namespace stitchlab::storage
