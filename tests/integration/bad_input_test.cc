// The bad-input corpus (tests/testdata/bad/): every file is refused with the error its header
// names, and nothing is stored. sweep/*.yaml go through the sweep-file parser; rpc/*.txtpb are
// requests sent to a real coordinator on loopback (the database's row counts must not move and
// the server must keep answering); dataset/* are blobs as a train or sample job would read them.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/strip.h"
#include "gmock/gmock.h"
#include "google/protobuf/text_format.h"
#include "gtest/gtest.h"
#include "proto/dataset_check.h"
#include "sweep/sweep_file.h"
#include "testing/coordinator_fixture.h"
#include "testing/db_snapshot.h"
#include "testing/sweeps.h"

namespace stitchlab {
namespace {

using ::testing::HasSubstr;
using testing::kUserToken;
using testing::kWorkerToken;

const std::string kCorpus = std::string(STITCHLAB_SOURCE_DIR) + "/tests/testdata/bad/";

std::vector<std::filesystem::path> Files(const std::string& folder) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(kCorpus + folder)) {
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string Read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// "# key: value" header lines at the top of a corpus file.
std::map<std::string, std::string> Header(const std::string& text) {
  std::map<std::string, std::string> header;
  size_t start = 0;
  while (text.compare(start, 2, "# ") == 0) {
    const size_t end = text.find('\n', start);
    const std::string line = text.substr(start + 2, end - start - 2);
    const size_t colon = line.find(':');
    if (colon != std::string::npos) {
      header[line.substr(0, colon)] =
          std::string(absl::StripAsciiWhitespace(line.substr(colon + 1)));
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return header;
}

TEST(BadInputCorpusTest, HoldsAtLeastFiftyFiles) {
  size_t count = 0;
  for (const char* folder : {"sweep", "rpc", "dataset"}) count += Files(folder).size();
  EXPECT_GE(count, 50u);
}

TEST(BadInputCorpusTest, EverySweepFileIsRefusedWithItsError) {
  const std::vector<std::filesystem::path> files = Files("sweep");
  ASSERT_GE(files.size(), 40u);
  for (const auto& path : files) {
    SCOPED_TRACE(path.filename().string());
    const std::string text = Read(path);
    const std::map<std::string, std::string> header = Header(text);
    ASSERT_TRUE(header.count("expect")) << "no '# expect:' line";
    absl::StatusOr<v1::SweepSpec> spec = ParseSweepFile(path.string());
    ASSERT_FALSE(spec.ok()) << "accepted";
    EXPECT_EQ(spec.status().code(), absl::StatusCode::kInvalidArgument) << spec.status();
    // FILE:LINE:COL: first, then the named field.
    EXPECT_TRUE(absl::StartsWith(spec.status().message(), path.string() + ":"))
        << spec.status().message();
    EXPECT_THAT(std::string(spec.status().message()), HasSubstr(": " + header.at("expect")));
  }
}

TEST(BadInputCorpusTest, EveryDatasetBlobIsRefusedBeforeUse) {
  const std::vector<std::filesystem::path> files = Files("dataset");
  ASSERT_GE(files.size(), 8u);
  for (const auto& path : files) {
    SCOPED_TRACE(path.filename().string());
    std::string bytes = Read(path);
    std::string expect = "not a stitchlab.v1.Dataset";
    if (path.extension() == ".txtpb") {
      expect = Header(bytes).at("expect");
      v1::Dataset dataset;
      ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(bytes, &dataset));
      bytes = dataset.SerializeAsString();
    }
    absl::StatusOr<v1::Dataset> parsed = ParseDataset(bytes, "train: input 'dataset'");
    ASSERT_FALSE(parsed.ok()) << "accepted";
    EXPECT_EQ(parsed.status().code(), absl::StatusCode::kDataLoss);
    EXPECT_THAT(std::string(parsed.status().message()), HasSubstr("train: input 'dataset': "));
    EXPECT_THAT(std::string(parsed.status().message()), HasSubstr(expect));
  }
}

class BadRpcTest : public testing::CoordinatorFixture {
 protected:
  // A sweep with one leased job, so that requests can name a real job, token and worker.
  void SetUp() override {
    CoordinatorFixture::SetUp();
    v1::SubmitSweepRequest submit;
    *submit.mutable_spec() = testing::Sweep("base", {testing::ProbeStage("p", 1)});
    v1::SubmitSweepResponse submitted;
    ASSERT_TRUE(user_->SubmitSweep(Context(kUserToken).get(), submit, &submitted).ok());
    worker_id_ = RegisterWorker("corpus");
    const v1::LeaseResponse leased = Lease(worker_id_);
    ASSERT_TRUE(leased.has_leased());
    job_id_ = leased.leased().job().id();
    token_ = leased.leased().job().lease().token();
  }

  template <typename Request>
  Request Parse(const std::string& text) {
    const std::string body = absl::StrReplaceAll(
        text, {{"$WORKER", worker_id_}, {"$JOB", job_id_}, {"$TOKEN", std::to_string(token_)}});
    Request request;
    EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(body, &request)) << body;
    return request;
  }

  grpc::Status Send(const std::string& rpc, const std::string& text) {
    if (rpc == "SubmitSweep") {
      v1::SubmitSweepResponse r;
      return user_->SubmitSweep(Context(kUserToken).get(), Parse<v1::SubmitSweepRequest>(text), &r);
    }
    if (rpc == "ValidateSweep") {
      v1::ValidateSweepResponse r;
      return user_->ValidateSweep(Context(kUserToken).get(), Parse<v1::ValidateSweepRequest>(text),
                                  &r);
    }
    if (rpc == "DescribeJob") {
      v1::DescribeJobResponse r;
      return user_->DescribeJob(Context(kUserToken).get(), Parse<v1::DescribeJobRequest>(text), &r);
    }
    if (rpc == "QueryResults") {
      v1::QueryResultsResponse r;
      return user_->QueryResults(Context(kUserToken).get(), Parse<v1::QueryResultsRequest>(text),
                                 &r);
    }
    if (rpc == "ListJobs") {
      v1::ListJobsResponse r;
      return user_->ListJobs(Context(kUserToken).get(), Parse<v1::ListJobsRequest>(text), &r);
    }
    if (rpc == "RetryJob") {
      v1::RetryJobResponse r;
      return user_->RetryJob(Context(kUserToken).get(), Parse<v1::RetryJobRequest>(text), &r);
    }
    if (rpc == "GetBlob") {
      auto context = Context(kUserToken);
      auto reader = user_->GetBlob(context.get(), Parse<v1::GetBlobRequest>(text));
      v1::BlobChunk chunk;
      while (reader->Read(&chunk)) {
      }
      return reader->Finish();
    }
    if (rpc == "Lease") {
      v1::LeaseResponse r;
      return worker_->Lease(Context(kWorkerToken).get(), Parse<v1::LeaseRequest>(text), &r);
    }
    if (rpc == "Heartbeat") {
      v1::HeartbeatResponse r;
      return worker_->Heartbeat(Context(kWorkerToken).get(), Parse<v1::HeartbeatRequest>(text), &r);
    }
    if (rpc == "Complete") {
      v1::CompleteResponse r;
      return worker_->Complete(Context(kWorkerToken).get(), Parse<v1::CompleteRequest>(text), &r);
    }
    if (rpc == "Fail") {
      v1::FailResponse r;
      return worker_->Fail(Context(kWorkerToken).get(), Parse<v1::FailRequest>(text), &r);
    }
    if (rpc == "ReportMetrics") {
      v1::ReportMetricsResponse r;
      return worker_->ReportMetrics(Context(kWorkerToken).get(),
                                    Parse<v1::ReportMetricsRequest>(text), &r);
    }
    if (rpc == "SaveCheckpoint") {
      v1::SaveCheckpointResponse r;
      return worker_->SaveCheckpoint(Context(kWorkerToken).get(),
                                     Parse<v1::SaveCheckpointRequest>(text), &r);
    }
    ADD_FAILURE() << "unknown rpc " << rpc;
    return grpc::Status::OK;
  }

  std::string worker_id_, job_id_;
  uint64_t token_ = 0;
};

TEST_F(BadRpcTest, EveryRequestIsRefusedWithItsErrorAndChangesNothing) {
  const std::vector<std::filesystem::path> files = Files("rpc");
  ASSERT_GE(files.size(), 20u);
  const auto before = testing::RowCounts(coordinator_->database());
  for (const auto& path : files) {
    SCOPED_TRACE(path.filename().string());
    const std::string text = Read(path);
    const std::map<std::string, std::string> header = Header(text);
    ASSERT_TRUE(header.count("rpc") && header.count("code") && header.count("expect"));
    const grpc::Status status = Send(header.at("rpc"), text);
    ASSERT_FALSE(status.ok()) << "accepted";
    const std::string code = header.at("code");
    const std::map<std::string, grpc::StatusCode> codes = {
        {"INVALID_ARGUMENT", grpc::StatusCode::INVALID_ARGUMENT},
        {"NOT_FOUND", grpc::StatusCode::NOT_FOUND},
        {"FAILED_PRECONDITION", grpc::StatusCode::FAILED_PRECONDITION}};
    ASSERT_TRUE(codes.count(code)) << code;
    EXPECT_EQ(status.error_code(), codes.at(code)) << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(header.at("expect")));
    EXPECT_EQ(testing::RowCounts(coordinator_->database()), before);
  }
  // Still serving, and the job still held by its lease.
  v1::HeartbeatRequest beat;
  beat.set_worker_id(worker_id_);
  beat.set_job_id(job_id_);
  beat.set_token(token_);
  v1::HeartbeatResponse beaten;
  EXPECT_TRUE(worker_->Heartbeat(Context(kWorkerToken).get(), beat, &beaten).ok());
}

}  // namespace
}  // namespace stitchlab
