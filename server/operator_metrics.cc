#include "server/operator_metrics.h"

#include <array>
#include <map>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "stitchlab/v1/job.pb.h"

namespace stitchlab::server {
namespace {

// Upper bounds of the duration histogram's buckets, in seconds (+Inf follows).
constexpr std::array<double, 9> kDurationBuckets = {1,   5,    15,       60,       300,
                                                    900, 3600, 4 * 3600, 16 * 3600};

std::string KindLabel(int64_t kind) {
  if (!v1::JobKind_IsValid(static_cast<int>(kind))) return absl::StrCat("kind_", kind);
  std::string name = v1::JobKind_Name(static_cast<v1::JobKind>(kind));
  return absl::AsciiStrToLower(name.substr(std::string("JOB_KIND_").size()));
}

std::string StateLabel(int state) {
  std::string name = v1::JobState_Name(static_cast<v1::JobState>(state));
  return absl::AsciiStrToLower(name.substr(std::string("JOB_STATE_").size()));
}

void Header(std::string& out, const char* name, const char* type, const char* help) {
  absl::StrAppend(&out, "# HELP ", name, " ", help, "\n# TYPE ", name, " ", type, "\n");
}

struct Histogram {
  std::array<int64_t, kDurationBuckets.size()> buckets{};
  int64_t count = 0;
  double sum = 0;
};

}  // namespace

absl::StatusOr<std::string> OperatorMetrics::Render() {
  // kind → state → count; kind → counters; kind → durations: one consistent snapshot.
  std::map<int64_t, std::map<int, int64_t>> jobs;
  std::map<int64_t, int64_t> retries, failures;
  std::map<int64_t, Histogram> durations;
  int64_t expirations = 0, releases = 0, live = 0, stale = 0, blob_bytes = 0, blob_count = 0;
  const int64_t now = clock_->NowMs();
  absl::Status read = db_->Read([&]() -> absl::Status {
    {
      storage::Statement q = db_->Prepare("SELECT kind, state, COUNT(*) FROM jobs GROUP BY 1, 2");
      for (;;) {
        absl::StatusOr<bool> row = q.Step();
        if (!row.ok()) return row.status();
        if (!*row) break;
        jobs[q.Int(0)][static_cast<int>(q.Int(1))] = q.Int(2);
      }
    }
    {
      // The scheduler's event details name the cause of each transition (scheduler.cc).
      storage::Statement q = db_->Prepare(
          "SELECT j.kind, "
          "SUM(e.to_state = 2 AND e.detail LIKE 'retry after: %'), "
          "SUM(e.detail LIKE 'attempts exhausted: %' OR e.detail LIKE 'non-retryable: %'), "
          "SUM(e.detail LIKE '%lease of % expired'), "
          "SUM(e.detail LIKE 'released by %') "
          "FROM events e JOIN jobs j ON j.id = e.job_id GROUP BY 1");
      for (;;) {
        absl::StatusOr<bool> row = q.Step();
        if (!row.ok()) return row.status();
        if (!*row) break;
        retries[q.Int(0)] = q.Int(1);
        failures[q.Int(0)] = q.Int(2);
        expirations += q.Int(3);
        releases += q.Int(4);
      }
    }
    {
      storage::Statement q = db_->Prepare(
          "SELECT kind, updated_ms - started_ms FROM jobs WHERE state = 4 AND started_ms > 0");
      for (;;) {
        absl::StatusOr<bool> row = q.Step();
        if (!row.ok()) return row.status();
        if (!*row) break;
        Histogram& h = durations[q.Int(0)];
        const double seconds = static_cast<double>(q.Int(1)) / 1000.0;
        ++h.count;
        h.sum += seconds;
        for (size_t b = 0; b < kDurationBuckets.size(); ++b) {
          if (seconds <= kDurationBuckets[b]) ++h.buckets[b];
        }
      }
    }
    {
      storage::Statement q =
          db_->Prepare("SELECT SUM(last_seen_ms >= ?), SUM(last_seen_ms < ?) FROM workers");
      q.Bind(1, now - 3 * lease_ms_).Bind(2, now - 3 * lease_ms_);
      absl::StatusOr<bool> row = q.Step();
      if (!row.ok()) return row.status();
      live = q.Int(0);
      stale = q.Int(1);
    }
    {
      storage::Statement q = db_->Prepare("SELECT COALESCE(SUM(size), 0), COUNT(*) FROM blobs");
      absl::StatusOr<bool> row = q.Step();
      if (!row.ok()) return row.status();
      blob_bytes = q.Int(0);
      blob_count = q.Int(1);
    }
    return absl::OkStatus();
  });
  if (!read.ok()) return read;

  std::string out;
  Header(out, "stitchlab_jobs", "gauge", "Jobs by state and kind.");
  for (const auto& [kind, states] : jobs) {
    for (int state = v1::JOB_STATE_PENDING; state <= v1::JOB_STATE_CANCELLED; ++state) {
      auto it = states.find(state);
      absl::StrAppend(&out, "stitchlab_jobs{state=\"", StateLabel(state), "\",kind=\"",
                      KindLabel(kind), "\"} ", it == states.end() ? 0 : it->second, "\n");
    }
  }
  Header(out, "stitchlab_lease_expirations_total", "counter",
         "Leases that expired without a heartbeat (worker lost or frozen).");
  absl::StrAppend(&out, "stitchlab_lease_expirations_total ", expirations, "\n");
  Header(out, "stitchlab_job_releases_total", "counter",
         "Jobs handed back unfinished by draining workers (no attempt spent).");
  absl::StrAppend(&out, "stitchlab_job_releases_total ", releases, "\n");
  Header(out, "stitchlab_job_retries_total", "counter",
         "Failed attempts (errors or expired leases) put back in the queue.");
  for (const auto& [kind, n] : retries) {
    absl::StrAppend(&out, "stitchlab_job_retries_total{kind=\"", KindLabel(kind), "\"} ", n, "\n");
  }
  Header(out, "stitchlab_job_failures_total", "counter", "Jobs that ended failed.");
  for (const auto& [kind, n] : failures) {
    absl::StrAppend(&out, "stitchlab_job_failures_total{kind=\"", KindLabel(kind), "\"} ", n, "\n");
  }
  Header(out, "stitchlab_job_duration_seconds", "histogram",
         "Succeeded jobs, first lease to completion.");
  for (const auto& [kind, h] : durations) {
    const std::string k = KindLabel(kind);
    for (size_t b = 0; b < kDurationBuckets.size(); ++b) {
      absl::StrAppend(&out, "stitchlab_job_duration_seconds_bucket{kind=\"", k, "\",le=\"",
                      absl::StrFormat("%g", kDurationBuckets[b]), "\"} ", h.buckets[b], "\n");
    }
    absl::StrAppend(&out, "stitchlab_job_duration_seconds_bucket{kind=\"", k, "\",le=\"+Inf\"} ",
                    h.count, "\n");
    absl::StrAppend(&out, "stitchlab_job_duration_seconds_sum{kind=\"", k, "\"} ",
                    absl::StrFormat("%.3f", h.sum), "\n");
    absl::StrAppend(&out, "stitchlab_job_duration_seconds_count{kind=\"", k, "\"} ", h.count, "\n");
  }
  Header(out, "stitchlab_workers", "gauge",
         "Registered workers, live if heard from within three lease lengths.");
  absl::StrAppend(&out, "stitchlab_workers{status=\"live\"} ", live, "\n");
  absl::StrAppend(&out, "stitchlab_workers{status=\"stale\"} ", stale, "\n");
  Header(out, "stitchlab_blob_bytes", "gauge", "Bytes in the blob store.");
  absl::StrAppend(&out, "stitchlab_blob_bytes ", blob_bytes, "\n");
  Header(out, "stitchlab_blobs", "gauge", "Blobs in the blob store.");
  absl::StrAppend(&out, "stitchlab_blobs ", blob_count, "\n");
  return out;
}

}  // namespace stitchlab::server
