#include "storage/blob_store.h"

#include "common/sha256.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "testing/temp_dir.h"

namespace stitchlab::storage {
namespace {

using ::testing::HasSubstr;

class BlobStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto opened = Database::Open(dir_.File("b.db"));
    ASSERT_TRUE(opened.ok()) << opened.status();
    db_ = *std::move(opened);
  }
  absl::StatusOr<BlobStore::PutResult> Put(const std::string& data, const std::string& declared,
                                           int64_t now = 1000) {
    return db_->Transaction([&] { return BlobStore(db_.get()).Put(data, declared, now); });
  }
  testing::TempDir dir_;
  std::unique_ptr<Database> db_;
};

TEST_F(BlobStoreTest, MultiChunkRoundTripIsVerified) {
  std::string data(static_cast<size_t>(2.5 * kBlobChunkBytes), '\0');
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<char>((i * 131) % 251);
  auto put = Put(data, Sha256Hex(data));
  ASSERT_TRUE(put.ok()) << put.status();
  EXPECT_FALSE(put->existed);
  auto info = db_->Read([&] { return BlobStore(db_.get()).Info(put->digest); });
  ASSERT_TRUE(info.ok() && info->has_value());
  EXPECT_EQ((*info)->size, static_cast<int64_t>(data.size()));
  EXPECT_EQ((*info)->chunks, 3);
  auto back = db_->Read([&] { return BlobStore(db_.get()).ReadAll(put->digest); });
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(*back, data);
}

TEST_F(BlobStoreTest, SecondPutOfSameContentIsNoOp) {
  ASSERT_TRUE(Put("hello", "").ok());
  auto again = Put("hello", Sha256Hex("hello"));
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->existed);
}

TEST_F(BlobStoreTest, MisdigestedUploadIsRefusedAndNothingStored) {
  const std::string wrong = Sha256Hex("something else");
  auto put = Put("hello", wrong);
  ASSERT_FALSE(put.ok());
  EXPECT_THAT(std::string(put.status().message()), HasSubstr("declared " + wrong));
  auto info = db_->Read([&] { return BlobStore(db_.get()).Info(Sha256Hex("hello")); });
  ASSERT_TRUE(info.ok());
  EXPECT_FALSE(info->has_value());
}

TEST_F(BlobStoreTest, CorruptChunkIsDataLoss) {
  auto put = Put("precious bytes", "");
  ASSERT_TRUE(put.ok());
  ASSERT_TRUE(
      db_->Transaction([&] { return db_->Exec("UPDATE blob_chunks SET data = x'00'"); }).ok());
  auto back = db_->Read([&] { return BlobStore(db_.get()).ReadAll(put->digest); });
  ASSERT_FALSE(back.ok());
  EXPECT_TRUE(absl::IsDataLoss(back.status()));
  EXPECT_THAT(std::string(back.status().message()), HasSubstr("chunk 0 is corrupt"));
}

TEST_F(BlobStoreTest, GarbageCollectionKeepsReferencedAndRecentBlobs) {
  auto old_unreferenced = Put("old", "", 1000);
  auto recent = Put("recent", "", 9000);
  ASSERT_TRUE(old_unreferenced.ok() && recent.ok());
  auto referenced = Put("referenced", "", 1000);
  ASSERT_TRUE(referenced.ok());
  ASSERT_TRUE(db_->Transaction([&] {
                   return db_->Exec(
                       "INSERT INTO jobs (id, kind, spec, state, priority, attempt, max_attempts,"
                       " not_before_ms, created_ms, updated_ms) VALUES ('j', 5, x'', 4, 0, 1, 3,"
                       " 0, 0, 0); INSERT INTO job_outputs VALUES ('j', 'out', '" +
                       referenced->digest + "')");
                 })
                  .ok());
  auto removed = db_->Transaction(
      [&] { return BlobStore(db_.get()).CollectGarbage(/*now_ms=*/10'000, /*grace_ms=*/5'000); });
  ASSERT_TRUE(removed.ok()) << removed.status();
  EXPECT_EQ(*removed, 1);
  for (const auto& [digest, present] : std::vector<std::pair<std::string, bool>>{
           {old_unreferenced->digest, false}, {recent->digest, true}, {referenced->digest, true}}) {
    auto info = db_->Read([&] { return BlobStore(db_.get()).Info(digest); });
    ASSERT_TRUE(info.ok());
    EXPECT_EQ(info->has_value(), present) << digest;
  }
}

}  // namespace
}  // namespace stitchlab::storage
