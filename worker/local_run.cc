#include "worker/local_run.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "common/sha256.h"
#include "common/status_macros.h"
#include "google/protobuf/util/json_util.h"
#include "proto/job_key.h"
#include "proto/names.h"
#include "proto/spec_validator.h"

namespace stitchlab::worker {
namespace {

namespace fs = std::filesystem;

absl::StatusOr<std::string> ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read ", path.string()));
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

absl::Status WriteFile(const fs::path& path, const std::string& data) {
  const fs::path partial = path.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    if (!out) return absl::InternalError(absl::StrCat("cannot write ", partial.string()));
  }
  std::error_code error;
  fs::rename(partial, path, error);  // atomic: a reader sees the old file or the whole new one.
  if (error) return absl::InternalError(absl::StrCat("cannot rename to ", path.string()));
  return absl::OkStatus();
}

// The JobContext of a local run: blobs in files, progress on stderr.
class LocalContext final : public JobContext {
 public:
  LocalContext(v1::LeasedJob leased, fs::path dir, std::string stage,
               const LocalRunOptions& options)
      : leased_(std::move(leased)),
        dir_(std::move(dir)),
        stage_(std::move(stage)),
        options_(options) {}

  const v1::LeasedJob& leased() const override { return leased_; }
  absl::StatusOr<std::string> FetchInput(const std::string& name) override {
    auto it = leased_.inputs().find(name);
    if (it == leased_.inputs().end()) {
      return absl::FailedPreconditionError(absl::StrCat("no input named '", name, "'"));
    }
    return FetchBlob(it->second);
  }
  absl::StatusOr<std::string> FetchBlob(const std::string& digest) override {
    STITCHLAB_ASSIGN_OR_RETURN(std::string data, ReadFile(dir_ / "blobs" / digest));
    if (Sha256Hex(data) != digest) {
      return absl::DataLossError(absl::StrCat("blob ", digest, " is corrupt on disk"));
    }
    return data;
  }
  absl::StatusOr<std::string> PutBlob(const std::string& data) override {
    const std::string digest = Sha256Hex(data);
    const fs::path path = dir_ / "blobs" / digest;
    if (!fs::exists(path)) STITCHLAB_RETURN_IF_ERROR(WriteFile(path, data));
    return digest;
  }
  void SetProgress(const v1::Progress& progress) override {
    const auto now = std::chrono::steady_clock::now();
    if (progress.step() != progress.total_steps() && now < next_print_) return;
    next_print_ = now + std::chrono::seconds(2);
    std::string line =
        absl::StrCat("[", stage_, "] ", progress.step(), "/", progress.total_steps());
    if (progress.loss() != 0)
      absl::StrAppend(&line, absl::StrFormat("  loss %.4g", progress.loss()));
    if (!progress.message().empty()) absl::StrAppend(&line, "  ", progress.message());
    if (progress.eta_seconds() > 0) {
      absl::StrAppend(&line, absl::StrFormat("  eta %.0f s", progress.eta_seconds()));
    }
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  absl::Status ReportMetrics(const std::vector<v1::MetricPoint>& points) override {
    std::ofstream out(dir_ / stage_ / "metrics.csv", std::ios::app);
    for (const v1::MetricPoint& p : points) {
      out << p.key() << ',' << p.step() << ',' << absl::StrFormat("%.9g", p.value()) << '\n';
    }
    return out ? absl::OkStatus() : absl::InternalError("cannot append to metrics.csv");
  }
  absl::Status SaveCheckpoint(int64_t step, const std::string& data) override {
    STITCHLAB_ASSIGN_OR_RETURN(const std::string digest, PutBlob(data));
    const v1::JobSpec& spec = leased_.job().spec();
    if (spec.has_train() && IsSnapshotStep(spec.train().train(), step)) {
      // Published with the outputs, as the coordinator does; kept across a resume.
      std::ofstream out(dir_ / "jobs" / (leased_.job().id() + ".snapshots"), std::ios::app);
      out << SnapshotOutput(step) << ' ' << digest << '\n';
      if (!out) return absl::InternalError("cannot append to the snapshots file");
    }
    return WriteFile(dir_ / "jobs" / (leased_.job().id() + ".checkpoint"), digest);
  }
  bool ShouldStop() const override { return options_.stop != nullptr && options_.stop->load(); }
  int threads() const override { return options_.threads; }

 private:
  v1::LeasedJob leased_;
  fs::path dir_;
  std::string stage_;
  const LocalRunOptions& options_;
  std::chrono::steady_clock::time_point next_print_{};
};

std::map<std::string, std::string> ParseOutputs(const std::string& text) {
  std::map<std::string, std::string> outputs;
  for (absl::string_view line : absl::StrSplit(text, '\n', absl::SkipEmpty())) {
    std::vector<std::string> parts = absl::StrSplit(line, ' ');
    if (parts.size() == 2) outputs[parts[0]] = parts[1];
  }
  return outputs;
}

// Stages the run needs: `only` and its ancestors, or every stage.
std::vector<bool> NeededStages(const std::vector<StageJob>& jobs, const std::string& only) {
  std::vector<bool> needed(jobs.size(), only.empty());
  if (only.empty()) return needed;
  for (size_t i = jobs.size(); i-- > 0;) {
    bool want = jobs[i].stage->name() == only;
    for (size_t j = i + 1; j < jobs.size() && !want; ++j) {
      if (!needed[j]) continue;
      for (const std::string& parent : jobs[j].parent_ids) want = want || parent == jobs[i].id;
    }
    needed[i] = want;
  }
  return needed;
}

}  // namespace

absl::Status RunTrialLocally(const v1::SweepSpec& sweep, const RunnerRegistry& registry,
                             const LocalRunOptions& options) {
  if (options.trial < 0 || options.trial >= sweep.trials_size()) {
    return absl::InvalidArgumentError(absl::StrCat("--trial: the sweep has ", sweep.trials_size(),
                                                   " trials, got ", options.trial));
  }
  const v1::TrialSpec& trial = sweep.trials(options.trial);
  const std::vector<StageJob> jobs = TrialJobs(trial);
  const std::vector<bool> needed = NeededStages(jobs, options.only_stage);
  if (std::find(needed.begin(), needed.end(), true) == needed.end()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--stage: no stage named '", options.only_stage, "'"));
  }
  const fs::path dir(options.out_dir);
  std::error_code error;
  fs::create_directories(dir / "blobs", error);
  fs::create_directories(dir / "jobs", error);
  if (error) return absl::InternalError(absl::StrCat("cannot create ", dir.string()));

  std::map<std::string, std::map<std::string, std::string>> outputs_by_job;
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (!needed[i]) continue;
    const StageJob& job = jobs[i];
    const std::string& stage = job.stage->name();
    const fs::path done_file = dir / "jobs" / (job.id + ".outputs");
    if (fs::exists(done_file)) {
      STITCHLAB_ASSIGN_OR_RETURN(const std::string text, ReadFile(done_file));
      outputs_by_job[job.id] = ParseOutputs(text);
      std::fprintf(stderr, "[%s] job %s already done in %s\n", stage.c_str(), job.id.c_str(),
                   dir.string().c_str());
      continue;
    }
    const v1::JobKind kind = KindOf(job.stage->spec());
    Runner* runner = registry.Find(kind);
    if (runner == nullptr) {
      return absl::UnimplementedError(absl::StrCat(stage, ": no runner for kind ", KindName(kind)));
    }
    v1::LeasedJob leased;
    v1::Job* leased_job = leased.mutable_job();
    leased_job->set_id(job.id);
    leased_job->set_kind(kind);
    *leased_job->mutable_spec() = job.stage->spec();
    leased_job->set_attempt(1);
    for (const std::string& parent : job.parent_ids) {
      leased_job->add_parent_ids(parent);
      for (const auto& [name, digest] : outputs_by_job[parent]) {
        leased.mutable_inputs()->insert({name, digest});
      }
    }
    const fs::path checkpoint_file = dir / "jobs" / (job.id + ".checkpoint");
    if (fs::exists(checkpoint_file)) {
      STITCHLAB_ASSIGN_OR_RETURN(const std::string digest, ReadFile(checkpoint_file));
      leased.set_resume_checkpoint(digest);
      std::fprintf(stderr, "[%s] resuming from checkpoint %s\n", stage.c_str(),
                   digest.substr(0, 12).c_str());
    }
    fs::create_directories(dir / stage, error);
    fs::remove(dir / stage / "metrics.csv", error);
    std::fprintf(stderr, "[%s] running %s job %s\n", stage.c_str(), KindName(kind).c_str(),
                 job.id.c_str());
    LocalContext context(leased, dir, stage, options);
    absl::StatusOr<JobOutcome> outcome = runner->Run(context);
    if (!outcome.ok()) {
      return absl::Status(outcome.status().code(),
                          absl::StrCat(stage, ": ", outcome.status().message()));
    }
    std::string json;
    google::protobuf::util::JsonPrintOptions json_options;
    json_options.add_whitespace = true;
    (void)google::protobuf::util::MessageToJsonString(outcome->result, &json, json_options);
    STITCHLAB_RETURN_IF_ERROR(WriteFile(dir / stage / "result.json", json));
    const fs::path snapshots_file = dir / "jobs" / (job.id + ".snapshots");
    if (fs::exists(snapshots_file)) {
      STITCHLAB_ASSIGN_OR_RETURN(const std::string text, ReadFile(snapshots_file));
      for (const auto& [name, digest] : ParseOutputs(text)) outcome->outputs.emplace(name, digest);
    }
    std::string listing;
    for (const auto& [name, digest] : outcome->outputs) {
      absl::StrAppend(&listing, name, " ", digest, "\n");
      STITCHLAB_ASSIGN_OR_RETURN(const std::string data, context.FetchBlob(digest));
      const bool png = absl::EndsWith(name, "_png");
      STITCHLAB_RETURN_IF_ERROR(WriteFile(dir / stage / (name + (png ? ".png" : ".pb")), data));
    }
    STITCHLAB_RETURN_IF_ERROR(WriteFile(done_file, listing));
    outputs_by_job[job.id] = outcome->outputs;
    std::fprintf(stderr, "[%s] done: %s\n", stage.c_str(), (dir / stage / "result.json").c_str());
  }
  return absl::OkStatus();
}

}  // namespace stitchlab::worker
