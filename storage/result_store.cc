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

absl::StatusOr<std::vector<v1::ResultRow>> ResultStore::RowsOfSweep(int64_t sweep_id) {
  Statement query = db_->Prepare(
      "SELECT t.id, t.idx, t.params, tj.stage, tj.job_id, j.state, r.result FROM trials t "
      "JOIN trial_jobs tj ON tj.trial_id = t.id JOIN jobs j ON j.id = tj.job_id "
      "LEFT JOIN results r ON r.job_id = tj.job_id WHERE t.sweep_id = ? "
      "ORDER BY t.idx, tj.rowid");
  query.Bind(1, sweep_id);
  std::vector<v1::ResultRow> rows;
  int64_t parsed_trial = -1;
  v1::Trial trial;
  for (;;) {
    STITCHLAB_ASSIGN_OR_RETURN(bool more, query.Step());
    if (!more) break;
    const auto state = static_cast<v1::JobState>(query.Int(5));
    const bool has_result = !query.IsNull(6);
    if (!has_result && state != v1::JOB_STATE_FAILED) continue;
    v1::JobResult result;
    if (has_result && !result.ParseFromString(query.Blob(6))) {
      return absl::DataLossError(absl::StrCat("result of job ", query.Text(4), ": does not parse"));
    }
    if (has_result && result.values().empty()) continue;
    if (query.Int(0) != parsed_trial) {
      trial.Clear();
      if (!trial.ParseFromString(query.Blob(2))) {
        return absl::DataLossError(absl::StrCat("trial ", query.Int(0), ": params do not parse"));
      }
      parsed_trial = query.Int(0);
    }
    v1::ResultRow& row = rows.emplace_back();
    row.set_sweep_id(sweep_id);
    row.set_trial_id(parsed_trial);
    row.set_trial_index(static_cast<int32_t>(query.Int(1)));
    row.mutable_params()->insert(trial.params().begin(), trial.params().end());
    row.set_stage(query.Text(3));
    row.set_job_id(query.Text(4));
    row.set_state(state);
    *row.mutable_values() = std::move(*result.mutable_values());
  }
  return rows;
}

}  // namespace stitchlab::storage
