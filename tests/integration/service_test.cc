// The coordinator's services through real gRPC on loopback: roles, bad input, blobs, the
// lease/complete cycle, results and watch.
#include "common/sha256.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "rpc/blob_stream.h"
#include "testing/coordinator_fixture.h"
#include "testing/db_snapshot.h"
#include "testing/sweeps.h"

namespace stitchlab {
namespace {

using ::testing::HasSubstr;
using testing::kAdminToken;
using testing::kUserToken;
using testing::kWorkerToken;

class ServiceTest : public testing::CoordinatorFixture {
 protected:
  grpc::Status Submit(const v1::SweepSpec& spec, const std::string& token = kUserToken,
                      v1::SubmitSweepResponse* response = nullptr) {
    v1::SubmitSweepRequest request;
    *request.mutable_spec() = spec;
    v1::SubmitSweepResponse ignored;
    return user_->SubmitSweep(Context(token).get(), request, response ? response : &ignored);
  }
  // Uploads raw chunk messages exactly as given.
  grpc::Status Upload(const std::vector<v1::BlobChunk>& chunks, v1::PutBlobResponse* response) {
    auto context = Context(kWorkerToken);
    auto writer = worker_->PutBlob(context.get(), response);
    for (const auto& chunk : chunks) writer->Write(chunk);
    writer->WritesDone();
    return writer->Finish();
  }
  static v1::BlobChunk Chunk(const std::string& digest, int64_t size, const std::string& data) {
    v1::BlobChunk chunk;
    chunk.set_digest(digest);
    chunk.set_total_size(size);
    chunk.set_data(data);
    return chunk;
  }
};

TEST_F(ServiceTest, TokensAndRolesAreEnforced) {
  const v1::SweepSpec spec = testing::Sweep("roles", {testing::ProbeStage("p", 1)});
  EXPECT_EQ(Submit(spec, "").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(Submit(spec, "not-a-known-token-at-all").error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  grpc::Status denied = Submit(spec, kWorkerToken);
  EXPECT_EQ(denied.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_THAT(denied.error_message(), HasSubstr("worker role"));
  EXPECT_THAT(denied.error_message(), ::testing::Not(HasSubstr(kWorkerToken)));
  v1::LeaseRequest lease;
  v1::LeaseResponse leased;
  EXPECT_EQ(worker_->Lease(Context(kUserToken).get(), lease, &leased).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_TRUE(Submit(spec, kAdminToken).ok());
  EXPECT_TRUE(Submit(spec, kUserToken).ok());
}

TEST_F(ServiceTest, BadInputIsRefusedWithClearErrorsAndChangesNothing) {
  ASSERT_TRUE(Submit(testing::Sweep("ok", {testing::ProbeStage("p", 1)})).ok());
  const std::string worker = RegisterWorker();
  const auto before = testing::RowCounts(coordinator_->database());

  v1::SweepSpec negative = testing::Sweep("neg", {testing::ProbeStage("p", 2)});
  negative.mutable_trials(0)
      ->mutable_stages(0)
      ->mutable_spec()
      ->mutable_probe()
      ->mutable_probe()
      ->set_steps(-4);
  grpc::Status s = Submit(negative);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(),
              HasSubstr("trial 0, stage p: steps: must be in [0, 1000000], got -4"));

  v1::SweepSpec no_kind = testing::Sweep("nokind", {testing::ProbeStage("p", 3)});
  no_kind.mutable_trials(0)->mutable_stages(0)->clear_spec();
  s = Submit(no_kind);
  EXPECT_THAT(s.error_message(), HasSubstr("kind: required"));

  v1::PutBlobResponse put;
  const std::string data = "payload";
  s = Upload({Chunk(Sha256Hex("other"), 7, data)}, &put);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("content hashes to " + Sha256Hex(data)));
  s = Upload({Chunk(Sha256Hex(data), 100, data)}, &put);
  EXPECT_THAT(s.error_message(), HasSubstr("upload cut short"));
  s = Upload({Chunk(Sha256Hex(data), 3, data)}, &put);
  EXPECT_THAT(s.error_message(), HasSubstr("more bytes than the declared"));
  s = Upload({Chunk("xyz", 7, data)}, &put);
  EXPECT_THAT(s.error_message(), HasSubstr("digest"));
  s = Upload({Chunk(Sha256Hex(data), int64_t{1} << 40, data)}, &put);
  EXPECT_THAT(s.error_message(), HasSubstr("total_size"));

  v1::LeaseRequest lease;
  lease.set_worker_id(worker);
  lease.add_kinds(static_cast<v1::JobKind>(42));
  v1::LeaseResponse leased;
  s = worker_->Lease(Context(kWorkerToken).get(), lease, &leased);
  EXPECT_THAT(s.error_message(), HasSubstr("kinds: unknown job kind 42"));

  v1::CompleteRequest complete;
  complete.set_job_id("0000000000000000");
  complete.set_token(99);
  v1::CompleteResponse completed;
  s = worker_->Complete(Context(kWorkerToken).get(), complete, &completed);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::NOT_FOUND);

  v1::GetBlobRequest get;
  get.set_digest(Sha256Hex("never stored"));
  auto context = Context(kUserToken);
  auto reader = user_->GetBlob(context.get(), get);
  v1::BlobChunk chunk;
  while (reader->Read(&chunk)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::NOT_FOUND);

  EXPECT_EQ(testing::RowCounts(coordinator_->database()), before);
}

TEST_F(ServiceTest, LargeBlobRoundTripsThroughBothServices) {
  std::string data(3 * 1024 * 1024 + 17, '\0');
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<char>(i * 2654435761u >> 13);
  v1::PutBlobResponse put;
  {
    auto context = Context(kWorkerToken);
    auto writer = worker_->PutBlob(context.get(), &put);
    EXPECT_EQ(WriteBlobStream(writer.get(), data), Sha256Hex(data));
    ASSERT_TRUE(writer->Finish().ok());
  }
  EXPECT_EQ(put.digest(), Sha256Hex(data));
  EXPECT_EQ(put.size(), static_cast<int64_t>(data.size()));
  EXPECT_FALSE(put.already_stored());
  auto context = Context(kAdminToken);  // no job claims the upload: only an admin may read it
  v1::GetBlobRequest get;
  get.set_digest(put.digest());
  auto reader = user_->GetBlob(context.get(), get);
  auto back = ReadBlobStream(reader.get(), put.digest());
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(*back, data);
}

TEST_F(ServiceTest, BlobReadsAreLimitedToWhatTheCallersRoleMaySee) {
  // parent → child; the parent's output D becomes the child's input; U is an upload no job
  // claims.
  ASSERT_TRUE(Submit(testing::Sweep("blobs", {testing::ProbeStage("parent", 1),
                                              testing::ProbeStage("child", 2, {"parent"})}))
                  .ok());
  const std::string worker = RegisterWorker();
  const auto lease = [&]() {
    v1::LeaseRequest request;
    request.set_worker_id(worker);
    v1::LeaseResponse response;
    EXPECT_TRUE(worker_->Lease(Context(kWorkerToken).get(), request, &response).ok());
    return response.leased().job();
  };
  const auto upload = [&](const std::string& data) {
    v1::PutBlobResponse put;
    EXPECT_TRUE(
        Upload({Chunk(Sha256Hex(data), static_cast<int64_t>(data.size()), data)}, &put).ok());
    return put.digest();
  };
  const auto read = [&](v1::UserService::Stub* user, v1::WorkerService::Stub* worker,
                        const std::string& token, const std::string& digest,
                        const std::string& job_id = "", uint64_t lease_token = 0) {
    v1::GetBlobRequest request;
    request.set_digest(digest);
    request.set_job_id(job_id);
    request.set_token(lease_token);
    auto context = Context(token);
    auto reader =
        user ? user->GetBlob(context.get(), request) : worker->GetBlob(context.get(), request);
    v1::BlobChunk chunk;
    while (reader->Read(&chunk)) {
    }
    return reader->Finish();
  };
  const v1::Job parent = lease();
  const std::string output = upload("the parent's dataset");
  v1::CompleteRequest complete;
  complete.set_job_id(parent.id());
  complete.set_token(parent.lease().token());
  (*complete.mutable_outputs())["dataset"] = output;
  v1::CompleteResponse completed;
  ASSERT_TRUE(worker_->Complete(Context(kWorkerToken).get(), complete, &completed).ok());
  const std::string unclaimed = upload("someone else's upload");
  const v1::Job child = lease();
  ASSERT_EQ(child.parent_ids(0), parent.id());
  const uint64_t token = child.lease().token();

  // The worker holding the child reads its input, and nothing else.
  EXPECT_TRUE(read(nullptr, worker_.get(), kWorkerToken, output, child.id(), token).ok());
  grpc::Status s = read(nullptr, worker_.get(), kWorkerToken, unclaimed, child.id(), token);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_THAT(s.error_message(), HasSubstr("is not an input or checkpoint of job " + child.id()));
  s = read(nullptr, worker_.get(), kWorkerToken, output);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("job_id:"));
  s = read(nullptr, worker_.get(), kWorkerToken, output, child.id(), token + 100);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  // The parent's lease is over: its job no longer lets the worker read anything.
  s = read(nullptr, worker_.get(), kWorkerToken, output, parent.id(), parent.lease().token());
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  // Users read job outputs, not unclaimed uploads; admins read anything.
  EXPECT_TRUE(read(user_.get(), nullptr, kUserToken, output).ok());
  s = read(user_.get(), nullptr, kUserToken, unclaimed);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_THAT(s.error_message(), HasSubstr("not a job output or checkpoint"));
  EXPECT_TRUE(read(user_.get(), nullptr, kAdminToken, unclaimed).ok());
  EXPECT_TRUE(read(nullptr, worker_.get(), kAdminToken, unclaimed).ok());
  // An unknown digest is NOT_FOUND for every role.
  EXPECT_EQ(read(user_.get(), nullptr, kUserToken, Sha256Hex("never")).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(ServiceTest, LeaseCompleteCycleFeedsResultsAndWatch) {
  v1::SubmitSweepResponse submitted;
  ASSERT_TRUE(
      Submit(testing::Sweep("cycle", {testing::ProbeStage("p", 7)}, 1), kUserToken, &submitted)
          .ok());
  ASSERT_TRUE(Submit(testing::Sweep("cycle2", {testing::ProbeStage("p", 8)}, 1)).ok());
  const std::string worker = RegisterWorker();
  v1::LeaseRequest lease;
  lease.set_worker_id(worker);
  v1::LeaseResponse leased;
  ASSERT_TRUE(worker_->Lease(Context(kWorkerToken).get(), lease, &leased).ok());
  ASSERT_TRUE(leased.has_leased());
  // Complete and lease the next job in one call.
  v1::CompleteRequest complete;
  complete.set_job_id(leased.leased().job().id());
  complete.set_token(leased.leased().job().lease().token());
  (*complete.mutable_result()->mutable_values())["completion"] = 0.75;
  *complete.mutable_lease_next() = lease;
  v1::CompleteResponse completed;
  ASSERT_TRUE(worker_->Complete(Context(kWorkerToken).get(), complete, &completed).ok());
  ASSERT_TRUE(completed.has_next());
  EXPECT_NE(completed.next().job().id(), leased.leased().job().id());

  v1::QueryResultsRequest query;
  query.mutable_sweep()->set_ref("cycle");
  v1::QueryResultsResponse results;
  ASSERT_TRUE(user_->QueryResults(Context(kUserToken).get(), query, &results).ok());
  ASSERT_EQ(results.rows_size(), 1);
  EXPECT_EQ(results.rows(0).stage(), "p");
  EXPECT_DOUBLE_EQ(results.rows(0).values().at("completion"), 0.75);

  // Watch ends by itself once every job of the sweep is final.
  v1::WatchSweepRequest watch;
  watch.mutable_sweep()->set_ref("cycle");
  auto context = Context(kUserToken);
  auto reader = user_->WatchSweep(context.get(), watch);
  v1::SweepStatus status;
  int updates = 0;
  while (reader->Read(&status)) ++updates;
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_GE(updates, 1);
  EXPECT_TRUE(status.sweep().done());
  EXPECT_EQ(status.sweep().counts().succeeded(), 1);
}

}  // namespace
}  // namespace stitchlab
