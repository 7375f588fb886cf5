#include "storage/sweep_store.h"

#include <cctype>
#include <map>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace stitchlab::storage {

absl::StatusOr<int64_t> SweepStore::InsertSweep(const v1::SweepSpec& spec, int64_t now_ms) {
  Statement insert =
      db_->Prepare("INSERT INTO sweeps (name, spec, created_ms) VALUES (?,?,?) RETURNING id");
  insert.Bind(1, spec.name()).BindBlob(2, spec.SerializeAsString()).Bind(3, now_ms);
  STITCHLAB_ASSIGN_OR_RETURN(bool row, insert.Step());
  if (!row) return absl::InternalError("insert sweep returned no id");
  return insert.Int(0);
}

absl::StatusOr<int64_t> SweepStore::InsertTrial(int64_t sweep_id, const v1::TrialSpec& trial) {
  v1::Trial params;
  params.mutable_params()->insert(trial.params().begin(), trial.params().end());
  Statement insert =
      db_->Prepare("INSERT INTO trials (sweep_id, idx, params) VALUES (?,?,?) RETURNING id");
  insert.Bind(1, sweep_id).Bind(2, int64_t{trial.index()}).BindBlob(3, params.SerializeAsString());
  STITCHLAB_ASSIGN_OR_RETURN(bool row, insert.Step());
  if (!row) return absl::InternalError("insert trial returned no id");
  return insert.Int(0);
}

absl::Status SweepStore::LinkStage(int64_t trial_id, const std::string& stage,
                                   const std::string& job_id) {
  return db_->Prepare("INSERT INTO trial_jobs (trial_id, stage, job_id) VALUES (?,?,?)")
      .Bind(1, trial_id)
      .Bind(2, stage)
      .Bind(3, job_id)
      .Run();
}

absl::Status SweepStore::SetCancelled(int64_t sweep_id) {
  return db_->Prepare("UPDATE sweeps SET cancelled=1 WHERE id=?").Bind(1, sweep_id).Run();
}

absl::StatusOr<int64_t> SweepStore::Resolve(const std::string& ref) {
  if (ref.empty()) return absl::InvalidArgumentError("sweep: required (an id or a name)");
  int64_t id = 0;
  if (absl::SimpleAtoi(ref, &id)) {
    Statement query = db_->Prepare("SELECT id FROM sweeps WHERE id=?");
    query.Bind(1, id);
    STITCHLAB_ASSIGN_OR_RETURN(bool found, query.Step());
    if (found) return id;
  }
  Statement query = db_->Prepare("SELECT id FROM sweeps WHERE name=? ORDER BY id DESC LIMIT 1");
  query.Bind(1, ref);
  STITCHLAB_ASSIGN_OR_RETURN(bool found, query.Step());
  if (!found) return absl::NotFoundError(absl::StrCat("sweep '", ref, "' not found"));
  return query.Int(0);
}

absl::StatusOr<v1::Sweep> SweepStore::Get(int64_t sweep_id, std::vector<KindRunTimes>* run_times) {
  v1::Sweep sweep;
  {
    Statement query = db_->Prepare("SELECT name, created_ms, cancelled FROM sweeps WHERE id=?");
    query.Bind(1, sweep_id);
    STITCHLAB_ASSIGN_OR_RETURN(bool found, query.Step());
    if (!found) return absl::NotFoundError(absl::StrCat("sweep ", sweep_id, " not found"));
    sweep.set_id(sweep_id);
    sweep.set_name(query.Text(0));
    sweep.set_created_unix_ms(query.Int(1));
    sweep.set_cancelled(query.Int(2) != 0);
  }
  // By state and kind: the counts and the run times in one pass (the IN set of a large sweep's
  // job ids is most of what an aggregate over it costs).
  Statement groups = db_->Prepare(
      "SELECT state, kind, COUNT(*), SUM(started_ms > 0), "
      "COALESCE(AVG(CASE WHEN started_ms > 0 THEN updated_ms - started_ms END), 0) FROM jobs "
      "WHERE id IN (SELECT tj.job_id FROM trial_jobs tj JOIN trials t ON t.id = tj.trial_id "
      "WHERE t.sweep_id=?) GROUP BY state, kind");
  groups.Bind(1, sweep_id);
  v1::SweepCounts* c = sweep.mutable_counts();
  std::map<int, KindRunTimes> kinds;
  for (;;) {
    STITCHLAB_ASSIGN_OR_RETURN(bool more, groups.Step());
    if (!more) break;
    const auto state = static_cast<v1::JobState>(groups.Int(0));
    const int kind = static_cast<int>(groups.Int(1));
    const int n = static_cast<int>(groups.Int(2));
    KindRunTimes& times = kinds[kind];
    times.kind = kind;
    c->set_total(c->total() + n);
    switch (state) {
      case v1::JOB_STATE_PENDING:
        c->set_pending(c->pending() + n);
        times.waiting += n;
        break;
      case v1::JOB_STATE_READY:
        c->set_ready(c->ready() + n);
        times.waiting += n;
        break;
      case v1::JOB_STATE_LEASED:
        c->set_leased(c->leased() + n);
        break;
      case v1::JOB_STATE_SUCCEEDED:
        c->set_succeeded(c->succeeded() + n);
        times.succeeded = groups.Int(3);
        times.mean_ms = groups.Real(4);
        break;
      case v1::JOB_STATE_FAILED:
        c->set_failed(c->failed() + n);
        break;
      case v1::JOB_STATE_CANCELLED:
        c->set_cancelled(c->cancelled() + n);
        break;
      default:
        break;
    }
  }
  sweep.set_done(c->pending() + c->ready() + c->leased() == 0);
  if (run_times != nullptr) {
    run_times->clear();
    for (const auto& [kind, times] : kinds) run_times->push_back(times);
  }
  return sweep;
}

absl::StatusOr<v1::SweepSpec> SweepStore::Spec(int64_t sweep_id) {
  Statement query = db_->Prepare("SELECT spec FROM sweeps WHERE id=?");
  query.Bind(1, sweep_id);
  STITCHLAB_ASSIGN_OR_RETURN(bool found, query.Step());
  if (!found) return absl::NotFoundError(absl::StrCat("sweep ", sweep_id, " not found"));
  v1::SweepSpec spec;
  if (!spec.ParseFromString(query.Blob(0))) {
    return absl::DataLossError(absl::StrCat("sweep ", sweep_id, ": stored spec does not parse"));
  }
  return spec;
}

absl::StatusOr<std::vector<int64_t>> SweepStore::Newest(int limit) {
  Statement query = db_->Prepare("SELECT id FROM sweeps ORDER BY id DESC LIMIT ?");
  query.Bind(1, int64_t{limit});
  std::vector<int64_t> ids;
  for (;;) {
    STITCHLAB_ASSIGN_OR_RETURN(bool more, query.Step());
    if (!more) break;
    ids.push_back(query.Int(0));
  }
  return ids;
}

absl::StatusOr<std::vector<v1::Trial>> SweepStore::Trials(int64_t sweep_id) {
  std::vector<v1::Trial> trials;
  {
    Statement query =
        db_->Prepare("SELECT id, idx, params FROM trials WHERE sweep_id=? ORDER BY idx");
    query.Bind(1, sweep_id);
    for (;;) {
      STITCHLAB_ASSIGN_OR_RETURN(bool more, query.Step());
      if (!more) break;
      v1::Trial trial;
      if (!trial.ParseFromString(query.Blob(2))) {
        return absl::DataLossError(absl::StrCat("trial ", query.Int(0), ": params do not parse"));
      }
      trial.set_id(query.Int(0));
      trial.set_index(static_cast<int32_t>(query.Int(1)));
      trials.push_back(std::move(trial));
    }
  }
  for (v1::Trial& trial : trials) {
    Statement stages =
        db_->Prepare("SELECT stage, job_id FROM trial_jobs WHERE trial_id=? ORDER BY rowid");
    stages.Bind(1, trial.id());
    for (;;) {
      STITCHLAB_ASSIGN_OR_RETURN(bool more, stages.Step());
      if (!more) break;
      v1::TrialStage* stage = trial.add_stages();
      stage->set_stage(stages.Text(0));
      stage->set_job_id(stages.Text(1));
    }
  }
  return trials;
}

absl::StatusOr<std::vector<std::string>> SweepStore::JobIds(int64_t sweep_id) {
  Statement query = db_->Prepare(
      "SELECT DISTINCT tj.job_id FROM trial_jobs tj JOIN trials t ON t.id = tj.trial_id "
      "WHERE t.sweep_id=? ORDER BY 1");
  query.Bind(1, sweep_id);
  return query.TextColumn();
}

absl::StatusOr<std::vector<std::string>> SweepStore::JobIdsInState(int64_t sweep_id,
                                                                   v1::JobState state, int limit) {
  constexpr char kOfSweep[] =
      "EXISTS (SELECT 1 FROM trial_jobs tj JOIN trials t ON t.id = tj.trial_id WHERE "
      "tj.job_id = j.id AND t.sweep_id=?)";
  // The literal state lets SQLite use the partial index jobs_leased (schema.cc).
  Statement query =
      state == v1::JOB_STATE_LEASED
          ? db_->Prepare(
                absl::StrCat("SELECT j.id FROM jobs j WHERE j.state = ", int{v1::JOB_STATE_LEASED},
                             " AND ", kOfSweep, " ORDER BY j.created_ms, j.id LIMIT ?"))
          : db_->Prepare(
                "SELECT id FROM jobs WHERE state=? AND id IN (SELECT tj.job_id FROM trial_jobs tj "
                "JOIN trials t ON t.id = tj.trial_id WHERE t.sweep_id=?) ORDER BY created_ms, id "
                "LIMIT ?");
  if (state == v1::JOB_STATE_LEASED) {
    query.Bind(1, sweep_id).Bind(2, int64_t{limit});
  } else {
    query.Bind(1, int64_t{state}).Bind(2, sweep_id).Bind(3, int64_t{limit});
  }
  return query.TextColumn();
}

absl::StatusOr<bool> SweepStore::UsedElsewhere(const std::string& job_id, int64_t sweep_id) {
  Statement query = db_->Prepare(
      "SELECT 1 FROM trial_jobs tj JOIN trials t ON t.id = tj.trial_id JOIN sweeps s ON "
      "s.id = t.sweep_id WHERE tj.job_id=? AND s.id<>? AND s.cancelled=0 LIMIT 1");
  query.Bind(1, job_id).Bind(2, sweep_id);
  return query.Step();
}

}  // namespace stitchlab::storage
