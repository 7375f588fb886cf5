#include <cstdio>
#include <fstream>
#include <optional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "client/commands.h"
#include "google/protobuf/util/json_util.h"
#include "proto/names.h"
#include "results/result_filter.h"
#include "results/table.h"

namespace stitchlab::client {
namespace {

std::string Time(int64_t unix_ms) {
  if (unix_ms <= 0) return "";
  return absl::FormatTime("%Y-%m-%d %H:%M:%S", absl::FromUnixMillis(unix_ms),
                          absl::LocalTimeZone());
}

std::string ProgressText(const v1::Job& job) {
  if (job.progress().total_steps() == 0) return "";
  return absl::StrCat(job.progress().step(), "/", job.progress().total_steps());
}

// The job states that `--state NAME` selects: a JobState name, or the words `sweep status` and
// the progress line count jobs by ("running" for leased, "waiting" for pending and ready).
std::optional<std::vector<v1::JobState>> StatesNamed(const std::string& name) {
  if (name == "running") return std::vector<v1::JobState>{v1::JOB_STATE_LEASED};
  if (name == "waiting") {
    return std::vector<v1::JobState>{v1::JOB_STATE_PENDING, v1::JOB_STATE_READY};
  }
  std::optional<int> parsed = ParseEnumName(v1::JobState_descriptor(), name);
  if (!parsed) return std::nullopt;
  return std::vector<v1::JobState>{static_cast<v1::JobState>(*parsed)};
}

}  // namespace

int JobsList(const CliContext& cli, const std::string& sweep, const std::string& state, int limit) {
  v1::ListJobsRequest request;
  request.mutable_sweep()->set_ref(sweep);
  std::vector<v1::JobState> states = {v1::JOB_STATE_UNSPECIFIED};  // unspecified: every state
  if (!state.empty()) {
    std::optional<std::vector<v1::JobState>> named = StatesNamed(state);
    if (!named) {
      return ReportError(absl::InvalidArgumentError(
          "--state: '" + state +
          "' is not pending, ready, leased, succeeded, failed or cancelled (or running: leased; "
          "waiting: pending or ready)"));
    }
    states = *named;
  }
  std::vector<v1::Job> jobs;
  for (v1::JobState one : states) {
    if (limit > 0 && static_cast<int>(jobs.size()) >= limit) break;
    request.set_state(one);
    if (limit > 0) request.set_limit(limit - static_cast<int>(jobs.size()));
    v1::ListJobsResponse response;
    if (absl::Status s = cli.Call(&UserStub::ListJobs, request, &response); !s.ok()) {
      return ReportError(s);
    }
    jobs.insert(jobs.end(), response.jobs().begin(), response.jobs().end());
  }
  Table table(
      {"id", "kind", "state", "attempt", "priority", "worker", "progress", "updated", "error"});
  for (const v1::Job& job : jobs) {
    table.AddRow({job.id(), KindName(job.kind()), StateName(job.state()),
                  absl::StrCat(job.attempt(), "/", job.max_attempts()),
                  absl::StrCat(job.priority()),
                  job.state() == v1::JOB_STATE_LEASED ? job.lease().worker_id() : "",
                  ProgressText(job), Time(job.updated_unix_ms()), job.error()});
  }
  std::printf("%s", table.Render(cli.format).c_str());
  return 0;
}

int JobsDescribe(const CliContext& cli, const std::string& job_id) {
  v1::DescribeJobRequest request;
  request.set_job_id(job_id);
  v1::DescribeJobResponse response;
  if (absl::Status s = cli.Call(&UserStub::DescribeJob, request, &response); !s.ok()) {
    return ReportError(s);
  }
  google::protobuf::util::JsonPrintOptions json;
  json.add_whitespace = true;
  json.preserve_proto_field_names = true;
  if (cli.format == "json") {
    std::string text;
    (void)google::protobuf::util::MessageToJsonString(response, &text, json);
    std::printf("%s\n", text.c_str());
    return 0;
  }
  const v1::Job& job = response.job();
  std::string spec;
  (void)google::protobuf::util::MessageToJsonString(job.spec(), &spec, json);
  std::printf("job %s\n  kind      %s\n  state     %s\n  attempt   %d of %d\n  priority  %d\n",
              job.id().c_str(), KindName(job.kind()).c_str(), StateName(job.state()).c_str(),
              job.attempt(), job.max_attempts(), job.priority());
  if (!job.error().empty()) std::printf("  error     %s\n", job.error().c_str());
  for (const std::string& parent : job.parent_ids())
    std::printf("  parent    %s\n", parent.c_str());
  for (const auto& [name, digest] : job.outputs()) {
    std::printf("  output    %s = %s\n", name.c_str(), digest.c_str());
  }
  for (const auto& [name, value] : response.result().values()) {
    std::printf("  result    %s = %s\n", name.c_str(), FormatNumber(value).c_str());
  }
  for (const std::string& key : response.metric_keys())
    std::printf("  metric    %s\n", key.c_str());
  std::printf("  spec      %s", spec.c_str());
  std::printf("  events\n");
  for (const v1::JobEvent& e : response.events()) {
    std::printf("    %s  %-9s → %-9s  attempt %d  %s\n", Time(e.unix_ms()).c_str(),
                e.from_state() ? StateName(e.from_state()).c_str() : "-",
                StateName(e.to_state()).c_str(), e.attempt(), e.detail().c_str());
  }
  return 0;
}

int JobsRetry(const CliContext& cli, const std::string& job_id) {
  v1::RetryJobRequest request;
  request.set_job_id(job_id);
  v1::RetryJobResponse response;
  if (absl::Status s = cli.Call(&UserStub::RetryJob, request, &response); !s.ok()) {
    return ReportError(s);
  }
  std::printf("job %s: %s again; %d descendants reset\n", response.job().id().c_str(),
              StateName(response.job().state()).c_str(), response.descendants_reset());
  return 0;
}

int JobsCancel(const CliContext& cli, const std::string& job_id) {
  v1::CancelJobRequest request;
  request.set_job_id(job_id);
  v1::CancelJobResponse response;
  if (absl::Status s = cli.Call(&UserStub::CancelJob, request, &response); !s.ok()) {
    return ReportError(s);
  }
  std::printf("%d jobs cancelled\n", response.jobs_cancelled());
  return 0;
}

int Metrics(const CliContext& cli, const std::string& job_id, const std::string& key) {
  v1::GetMetricsRequest request;
  request.set_job_id(job_id);
  request.set_key(key);
  v1::GetMetricsResponse response;
  if (absl::Status s = cli.Call(&UserStub::GetMetrics, request, &response); !s.ok()) {
    return ReportError(s);
  }
  Table table({"key", "step", "value"});
  for (const v1::MetricPoint& p : response.points()) {
    table.AddRow({p.key(), absl::StrCat(p.step()), FormatNumber(p.value())});
  }
  std::printf("%s", table.Render(cli.format).c_str());
  return 0;
}

int Results(const CliContext& cli, const std::string& sweep, const std::string& filter,
            const std::string& order_by) {
  absl::StatusOr<ResultFilter> parsed = ResultFilter::Parse(filter);
  if (!parsed.ok()) return ReportError(parsed.status());
  v1::QueryResultsRequest request;
  request.mutable_sweep()->set_ref(sweep);
  request.set_filter(filter);  // the coordinator filters; parsing here only fails early
  v1::QueryResultsResponse response;
  if (absl::Status s = cli.Call(&UserStub::QueryResults, request, &response); !s.ok()) {
    return ReportError(s);
  }
  std::vector<v1::ResultRow> rows(response.rows().begin(), response.rows().end());
  ResultColumns columns;
  for (const v1::ResultRow& row : rows) columns.Add(row);
  if (!order_by.empty()) {
    const std::string key = order_by[0] == '-' ? order_by.substr(1) : order_by;
    if (!columns.Has(key)) {
      return ReportError(absl::InvalidArgumentError("--order-by: no column named '" + key + "'"));
    }
  }
  OrderRows(rows, order_by);
  const std::vector<std::string> headers = columns.Names();
  Table table(headers);
  for (const v1::ResultRow& row : rows) {
    std::vector<std::string> cells;
    for (const std::string& h : headers) cells.push_back(Lookup(row, h).value_or(""));
    table.AddRow(std::move(cells));
  }
  std::printf("%s", table.Render(cli.format).c_str());
  return 0;
}

int BlobGet(const CliContext& cli, const std::string& digest, const std::string& out_path) {
  absl::StatusOr<std::string> data = cli.FetchBlob(digest);
  if (!data.ok()) return ReportError(data.status());
  std::ofstream out(out_path, std::ios::binary);
  out.write(data->data(), static_cast<std::streamsize>(data->size()));
  if (!out) return ReportError(absl::UnavailableError("cannot write " + out_path));
  std::printf("%s: %zu bytes, sha256 verified\n", out_path.c_str(), data->size());
  return 0;
}

int Workers(const CliContext& cli) {
  v1::ListWorkersResponse response;
  if (absl::Status s = cli.Call(&UserStub::ListWorkers, v1::ListWorkersRequest(), &response);
      !s.ok()) {
    return ReportError(s);
  }
  Table table({"id", "name", "host", "threads", "jobs_done", "current_job", "last_seen"});
  for (const v1::WorkerInfo& w : response.workers()) {
    table.AddRow({w.id(), w.name(), w.host(), absl::StrCat(w.threads()),
                  absl::StrCat(w.jobs_done()), w.current_job(), Time(w.last_seen_unix_ms())});
  }
  std::printf("%s", table.Render(cli.format).c_str());
  return 0;
}

}  // namespace stitchlab::client
