#include <unistd.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "client/commands.h"
#include "client/progress_log.h"
#include "client/progress_view.h"
#include "google/protobuf/util/json_util.h"
#include "proto/names.h"
#include "results/table.h"
#include "sweep/sweep_file.h"

namespace stitchlab::client {
namespace {

std::string ToJson(const google::protobuf::Message& message) {
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(message, &json, options);
  return json;
}

std::string Counts(const v1::SweepCounts& c) {
  return absl::StrCat(c.succeeded(), "/", c.total(), " succeeded, ", c.failed(), " failed, ",
                      c.cancelled(), " cancelled, ", c.leased(), " running, ",
                      c.ready() + c.pending(), " waiting");
}

// The sweep file with its `--set` arguments applied.
absl::StatusOr<v1::SweepSpec> ParseWithOverrides(const std::string& file,
                                                 const std::vector<std::string>& overrides) {
  absl::StatusOr<std::vector<SweepOverride>> parsed = ParseOverrides(overrides);
  if (!parsed.ok()) return parsed.status();
  return ParseSweepFile(file, *parsed);
}

}  // namespace

int SweepValidate(const CliContext& cli, const std::vector<std::string>& files,
                  const std::vector<std::string>& overrides) {
  std::vector<v1::SweepSpec> specs;
  for (const std::string& file : files) {
    absl::StatusOr<v1::SweepSpec> spec = ParseWithOverrides(file, overrides);
    if (!spec.ok()) return ReportError(spec.status());
    specs.push_back(*std::move(spec));
  }
  // Several files: one JSON object per line, in the order given.
  if (cli.format == "json") {
    for (const v1::SweepSpec& spec : specs) std::printf("%s\n", ToJson(spec).c_str());
    return 0;
  }
  int trials = 0;
  for (size_t i = 0; i < specs.size(); ++i) {
    std::printf("%s", DescribeTrials(specs[i]).c_str());
    std::printf("%s: valid, %d trials\n", files[i].c_str(), specs[i].trials_size());
    trials += specs[i].trials_size();
  }
  if (specs.size() > 1) {
    std::printf("%zu files together: %d trials, %s\n", specs.size(), trials,
                DescribeDistinctJobs(specs).c_str());
  }
  if (cli.channel.address.empty()) return 0;
  // With a coordinator at hand, also say how much of the work is stored already.
  auto stub = cli.Stub();
  if (!stub.ok()) return ReportError(stub.status());
  for (size_t i = 0; i < specs.size(); ++i) {
    grpc::ClientContext context;
    cli.Prepare(&context);
    v1::ValidateSweepRequest request;
    *request.mutable_spec() = std::move(specs[i]);
    v1::ValidateSweepResponse response;
    if (absl::Status s = cli.Call(&UserStub::ValidateSweep, request, &response); !s.ok()) {
      return ReportError(s);
    }
    std::printf(
        "coordinator %s: %s: %d distinct jobs, %d of them stored already (reused on "
        "submit)\n",
        cli.channel.address.c_str(), files[i].c_str(), response.distinct_jobs(),
        response.jobs_already_stored());
  }
  return 0;
}

int SweepSubmit(const CliContext& cli, const std::string& file, bool watch,
                const std::vector<std::string>& overrides, const std::string& origin) {
  absl::StatusOr<v1::SweepSpec> spec = ParseWithOverrides(file, overrides);
  if (spec.ok() && !origin.empty()) spec->set_source_path(origin);
  if (!spec.ok()) return ReportError(spec.status());
  v1::SubmitSweepRequest request;
  *request.mutable_spec() = *std::move(spec);
  v1::SubmitSweepResponse response;
  if (absl::Status s = cli.Call(&UserStub::SubmitSweep, request, &response); !s.ok()) {
    return ReportError(s);
  }
  if (cli.format == "json") {
    std::printf("%s\n", ToJson(response).c_str());
  } else {
    std::printf("sweep %lld (%s): %d trials, %d new jobs, %d reused\n",
                static_cast<long long>(response.sweep().id()), response.sweep().name().c_str(),
                request.spec().trials_size(), response.jobs_created(), response.jobs_reused());
  }
  std::fflush(stdout);
  return watch ? SweepWatch(cli, absl::StrCat(response.sweep().id())) : 0;
}

int SweepList(const CliContext& cli, int limit) {
  v1::ListSweepsRequest request;
  request.set_limit(limit);
  v1::ListSweepsResponse response;
  if (absl::Status s = cli.Call(&UserStub::ListSweeps, request, &response); !s.ok()) {
    return ReportError(s);
  }
  Table table({"id", "name", "jobs", "succeeded", "failed", "running", "waiting", "done"});
  for (const v1::Sweep& s : response.sweeps()) {
    const v1::SweepCounts& c = s.counts();
    table.AddRow({absl::StrCat(s.id()), s.name(), absl::StrCat(c.total()),
                  absl::StrCat(c.succeeded()), absl::StrCat(c.failed()), absl::StrCat(c.leased()),
                  absl::StrCat(c.ready() + c.pending()),
                  s.cancelled() ? "cancelled" : (s.done() ? "yes" : "no")});
  }
  std::printf("%s", table.Render(cli.format).c_str());
  return 0;
}

int SweepStatus(const CliContext& cli, const std::string& sweep) {
  v1::GetSweepStatusRequest request;
  request.mutable_sweep()->set_ref(sweep);
  v1::SweepStatus status;
  if (absl::Status s = cli.Call(&UserStub::GetSweepStatus, request, &status); !s.ok()) {
    return ReportError(s);
  }
  if (cli.format == "json") {
    std::printf("%s\n", ToJson(status).c_str());
    return 0;
  }
  std::printf("sweep %lld (%s): %s\n%s\n", static_cast<long long>(status.sweep().id()),
              status.sweep().name().c_str(), Counts(status.sweep().counts()).c_str(),
              ProgressLine(status).c_str());
  for (const v1::Job& job : status.failed_jobs()) {
    std::printf("failed %s (%s): %s\n", job.id().c_str(), KindName(job.kind()).c_str(),
                job.error().c_str());
  }
  return 0;
}

int SweepSpecOf(const CliContext& cli, const std::string& sweep) {
  v1::GetSweepSpecRequest request;
  request.mutable_sweep()->set_ref(sweep);
  v1::SweepSpec spec;
  if (absl::Status s = cli.Call(&UserStub::GetSweepSpec, request, &spec); !s.ok()) {
    return ReportError(s);
  }
  if (cli.format == "json") {
    std::printf("%s\n", ToJson(spec).c_str());
    return 0;
  }
  std::string command = absl::StrCat("stitchlab sweep submit ", spec.source_path());
  for (const std::string& override : spec.overrides()) {
    absl::StrAppend(&command, " --set '", override, "'");
  }
  std::printf("# sweep %s as submitted, from %s%s\n# regenerate: %s\n", spec.name().c_str(),
              spec.source_path().c_str(),
              spec.overrides().empty() ? ""
                                       : absl::StrCat(" with ", spec.overrides_size(), " override",
                                                      spec.overrides_size() == 1 ? "" : "s")
                                             .c_str(),
              command.c_str());
  std::fputs(spec.source().c_str(), stdout);
  if (!spec.source().empty() && spec.source().back() != '\n') std::fputs("\n", stdout);
  return 0;
}

int SweepWatch(const CliContext& cli, const std::string& sweep) {
  auto stub = cli.Stub();
  if (!stub.ok()) return ReportError(stub.status());
  grpc::ClientContext context;
  cli.Prepare(&context, 0);
  v1::WatchSweepRequest request;
  request.mutable_sweep()->set_ref(sweep);
  request.set_interval_ms(1000);
  auto reader = (*stub)->WatchSweep(&context, request);
  absl::StatusOr<ProgressMode> mode = ParseProgressMode(cli.progress, isatty(fileno(stdout)));
  if (!mode.ok()) return ReportError(mode.status());
  ProgressLog log(*mode);
  v1::SweepStatus status;
  bool any = false;
  while (reader->Read(&status)) {
    any = true;
    if (cli.format == "json") {
      std::printf("{\"succeeded\": %d, \"failed\": %d, \"total\": %d, \"eta_seconds\": %.1f}\n",
                  status.sweep().counts().succeeded(), status.sweep().counts().failed(),
                  status.sweep().counts().total(), status.eta_seconds());
    } else {
      std::fputs(log.Update(status, absl::Now()).c_str(), stdout);
    }
    std::fflush(stdout);
  }
  if (cli.format != "json") std::fputs(log.Finish().c_str(), stdout);
  if (absl::Status s = FromGrpc(reader->Finish()); !s.ok()) return ReportError(s);
  if (!any) return ReportError(absl::UnavailableError("watch: no status received"));
  const v1::SweepCounts& c = status.sweep().counts();
  if (cli.format != "json") {
    std::printf("sweep %lld %s: %s\n", static_cast<long long>(status.sweep().id()),
                c.failed() + c.cancelled() > 0 ? "ended with failures" : "succeeded",
                Counts(c).c_str());
  }
  for (const v1::Job& job : status.failed_jobs()) {
    std::fprintf(stderr, "failed %s (%s): %s\n", job.id().c_str(), KindName(job.kind()).c_str(),
                 job.error().c_str());
  }
  return c.failed() + c.cancelled() > 0 ? 3 : 0;
}

int SweepCancel(const CliContext& cli, const std::string& sweep) {
  v1::CancelSweepRequest request;
  request.mutable_sweep()->set_ref(sweep);
  v1::CancelSweepResponse response;
  if (absl::Status s = cli.Call(&UserStub::CancelSweep, request, &response); !s.ok()) {
    return ReportError(s);
  }
  std::printf("sweep %s: %d jobs cancelled\n", sweep.c_str(), response.jobs_cancelled());
  return 0;
}

int SweepPriority(const CliContext& cli, const std::string& sweep, int priority) {
  v1::SetSweepPriorityRequest request;
  request.mutable_sweep()->set_ref(sweep);
  request.set_priority(priority);
  v1::SetSweepPriorityResponse response;
  if (absl::Status s = cli.Call(&UserStub::SetSweepPriority, request, &response); !s.ok()) {
    return ReportError(s);
  }
  std::printf("sweep %s: %d waiting job%s moved to priority %d\n", sweep.c_str(),
              response.jobs_updated(), response.jobs_updated() == 1 ? "" : "s", priority);
  return 0;
}

}  // namespace stitchlab::client
