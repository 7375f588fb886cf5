// The coordinator on a database that cannot grow (a full file system, or the --max-db-mib cap:
// both reach SQLite as SQLITE_FULL) and on one it must not change (--read-only): new work is
// refused with a clear error, the server stays up, and everything committed before stays exactly as
// it was.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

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
using testing::kUserToken;
using testing::kWorkerToken;

class StorageFaultsTest : public testing::CoordinatorFixture {
 protected:
  void Customize(server::CoordinatorOptions& options) override {
    if (!db_path_.empty()) options.db_path = db_path_;
    options.read_only = read_only_;
    options.max_db_bytes = max_db_bytes_;
  }
  // Restarts the coordinator on the same file with these settings.
  void Start(bool read_only, int64_t max_db_bytes) {
    read_only_ = read_only;
    max_db_bytes_ = max_db_bytes;
    StartCoordinator();
  }
  grpc::Status Submit(const v1::SweepSpec& spec) {
    v1::SubmitSweepRequest request;
    *request.mutable_spec() = spec;
    v1::SubmitSweepResponse response;
    return user_->SubmitSweep(Context(kUserToken).get(), request, &response);
  }
  grpc::Status Upload(const std::string& data) {
    v1::PutBlobResponse response;
    auto context = Context(kWorkerToken);
    auto writer = worker_->PutBlob(context.get(), &response);
    WriteBlobStream(writer.get(), data);
    return writer->Finish();
  }
  absl::StatusOr<std::string> Download(const std::string& digest) {
    v1::GetBlobRequest request;
    request.set_digest(digest);
    auto context = Context(testing::kAdminToken);  // uploads no job claimed: admins only
    auto reader = user_->GetBlob(context.get(), request);
    return ReadBlobStream(reader.get(), digest);
  }
  v1::QueryResultsResponse Results(const std::string& sweep) {
    v1::QueryResultsRequest query;
    query.mutable_sweep()->set_ref(sweep);
    v1::QueryResultsResponse results;
    grpc::Status s = user_->QueryResults(Context(kUserToken).get(), query, &results);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return results;
  }
  // Runs the one job of `sweep` to success with result value "v" = 1.5.
  void RunOneJob() {
    const v1::LeaseResponse leased = Lease(RegisterWorker("w"));
    ASSERT_TRUE(leased.has_leased());
    v1::CompleteRequest complete;
    complete.set_job_id(leased.leased().job().id());
    complete.set_token(leased.leased().job().lease().token());
    (*complete.mutable_result()->mutable_values())["v"] = 1.5;
    v1::CompleteResponse completed;
    ASSERT_TRUE(worker_->Complete(Context(kWorkerToken).get(), complete, &completed).ok());
  }
  static std::string Blob(int i, size_t size) {
    std::string data(size, '\0');
    for (size_t k = 0; k < size; ++k) data[k] = static_cast<char>((k * 2654435761u + i) >> 11);
    return data;
  }
  std::string FileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }

  void FillRefuseAndRecover(const std::function<void()>& make_room);

  std::string db_path_;  // empty: the fixture's file
  bool read_only_ = false;
  int64_t max_db_bytes_ = 0;
};

// Fills the running coordinator's database until writes are refused, checks that the refusal is
// clean and that everything committed reads back, then calls `make_room` (which restarts the
// coordinator with space) and checks that the same file takes the refused submission.
void StorageFaultsTest::FillRefuseAndRecover(const std::function<void()>& make_room) {
  ASSERT_TRUE(Submit(testing::Sweep("before", {testing::ProbeStage("p", 1)})).ok());
  RunOneJob();
  // Fill it: large blobs until one is refused, then small ones, so that next to nothing is free.
  std::vector<std::string> stored;
  grpc::Status full;
  for (const size_t size : {size_t{96} << 10, size_t{2} << 10}) {
    for (int i = 0; i < 2000; ++i) {
      const std::string data = Blob(static_cast<int>(stored.size()), size);
      full = Upload(data);
      if (!full.ok()) break;
      stored.push_back(data);
    }
    ASSERT_FALSE(full.ok()) << "never full";
  }
  EXPECT_EQ(full.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << full.error_message();
  EXPECT_THAT(full.error_message(), HasSubstr("database disk is full"));
  ASSERT_GE(stored.size(), 10u);

  const auto counts = testing::RowCounts(coordinator_->database());
  v1::SweepSpec big = testing::Sweep("after", {testing::ProbeStage("p", 2)}, 400);
  grpc::Status refused = Submit(big);
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.error_message(), HasSubstr("database disk is full"));
  EXPECT_EQ(testing::RowCounts(coordinator_->database()), counts);

  // Still serving, and everything committed reads back intact.
  ASSERT_EQ(Results("before").rows_size(), 1);
  EXPECT_DOUBLE_EQ(Results("before").rows(0).values().at("v"), 1.5);
  for (const std::string& data : stored) {
    absl::StatusOr<std::string> back = Download(Sha256Hex(data));
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(*back, data);
  }
  make_room();
  ASSERT_TRUE(Submit(big).ok());
  EXPECT_EQ(Results("before").rows_size(), 1);
  for (const std::string& data : stored) EXPECT_TRUE(Download(Sha256Hex(data)).ok());
}

TEST_F(StorageFaultsTest, DatabaseAtItsCapRefusesNewWorkAndLosesNothingCommitted) {
  Start(/*read_only=*/false, /*max_db_bytes=*/2 << 20);
  FillRefuseAndRecover([&] { Start(/*read_only=*/false, /*max_db_bytes=*/0); });
}

// The same on a real full file system: a 3 MiB tmpfs (needs root and mount; skipped otherwise).
TEST_F(StorageFaultsTest, FullDiskRefusesNewWorkAndLosesNothingCommitted) {
  const std::string mount_point = dir_.File("small-disk");
  std::filesystem::create_directory(mount_point);
  const std::string mount = "mount -t tmpfs -o size=3m stitchlab-test-tmpfs " + mount_point;
  if (geteuid() != 0 || std::system((mount + " 2>/dev/null").c_str()) != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  }
  struct Unmount {
    std::string path;
    ~Unmount() { std::system(("umount -l " + path).c_str()); }
  } unmount{mount_point};
  db_path_ = mount_point + "/coordinator.db";
  Start(/*read_only=*/false, 0);
  FillRefuseAndRecover([&] {
    ASSERT_EQ(std::system(("mount -o remount,size=64m " + mount_point).c_str()), 0);
    Start(/*read_only=*/false, 0);
  });
  coordinator_.reset();  // before the file system goes away
}

TEST_F(StorageFaultsTest, ReadOnlyCoordinatorServesResultsAndRefusesWork) {
  ASSERT_TRUE(Submit(testing::Sweep("done", {testing::ProbeStage("p", 1)})).ok());
  RunOneJob();
  const std::string blob = Blob(7, 300'000);
  ASSERT_TRUE(Upload(blob).ok());
  // A copy taken while the coordinator runs, as a SIGKILL would leave it: committed transactions
  // still in the write-ahead log. Serving it read-only would hide them, so it is refused.
  const std::string path = dir_.File("coordinator.db");
  std::filesystem::copy_file(path, dir_.File("crashed.db"));
  std::filesystem::copy_file(path + "-wal", dir_.File("crashed.db-wal"));
  storage::DatabaseOptions read_only;
  read_only.read_only = true;
  auto crashed = storage::Database::Open(dir_.File("crashed.db"), read_only);
  ASSERT_FALSE(crashed.ok());
  EXPECT_TRUE(absl::IsFailedPrecondition(crashed.status())) << crashed.status();
  EXPECT_THAT(std::string(crashed.status().message()), HasSubstr("write-ahead log"));
  coordinator_.reset();  // clean shutdown: the log is folded into the file.
  const std::string before = FileBytes(path);

  Start(/*read_only=*/true, 0);
  ASSERT_EQ(Results("done").rows_size(), 1);
  absl::StatusOr<std::string> back = Download(Sha256Hex(blob));
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(*back, blob);
  grpc::Status refused = Submit(testing::Sweep("new", {testing::ProbeStage("p", 2)}));
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(refused.error_message(), HasSubstr("is open read-only"));
  v1::RegisterRequest request;
  request.set_name("w2");
  v1::RegisterResponse registered;
  grpc::Status s = worker_->Register(Context(kWorkerToken).get(), request, &registered);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(Upload(Blob(8, 1000)).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  coordinator_.reset();
  EXPECT_EQ(FileBytes(path), before);
  EXPECT_FALSE(std::filesystem::exists(path + "-shm"));
}

}  // namespace
}  // namespace stitchlab
