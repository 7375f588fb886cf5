#include "storage/sweep_store.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "storage/job_store.h"
#include "testing/temp_dir.h"

namespace stitchlab::storage {
namespace {

using ::testing::HasSubstr;

class SweepStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto opened = Database::Open(dir_.File("s.db"));
    ASSERT_TRUE(opened.ok());
    db_ = *std::move(opened);
  }
  int64_t AddSweep(const std::string& name) {
    v1::SweepSpec spec;
    spec.set_name(name);
    return *db_->Transaction([&] { return SweepStore(db_.get()).InsertSweep(spec, 1); });
  }
  absl::StatusOr<int64_t> Resolve(const std::string& ref) {
    return db_->Read([&] { return SweepStore(db_.get()).Resolve(ref); });
  }
  testing::TempDir dir_;
  std::unique_ptr<Database> db_;
};

TEST_F(SweepStoreTest, ResolvesIdsAndNamesToTheNewestOfThatName) {
  const int64_t first = AddSweep("grid");
  const int64_t second = AddSweep("grid");
  const int64_t numeric_name = AddSweep("7");
  EXPECT_EQ(*Resolve(std::to_string(first)), first);
  EXPECT_EQ(*Resolve("grid"), second);
  EXPECT_EQ(*Resolve("7"), numeric_name);  // no sweep 7: the name matches.
  auto missing = Resolve("nope");
  EXPECT_TRUE(absl::IsNotFound(missing.status()));
  EXPECT_THAT(std::string(missing.status().message()), HasSubstr("sweep 'nope' not found"));
}

TEST_F(SweepStoreTest, JobIdPrefixResolvesUniquelyOrSaysWhy) {
  for (const char* id : {"abc123", "abd999"}) {
    v1::Job job;
    job.set_id(id);
    job.set_kind(v1::JOB_KIND_PROBE);
    job.set_state(v1::JOB_STATE_READY);
    ASSERT_TRUE(db_->Transaction([&] { return JobStore(db_.get()).Insert(job); }).ok());
  }
  auto resolve = [&](const std::string& prefix) {
    return db_->Read([&] { return JobStore(db_.get()).Resolve(prefix); });
  };
  EXPECT_EQ(*resolve("abc"), "abc123");
  EXPECT_EQ(*resolve("abd999"), "abd999");
  EXPECT_THAT(std::string(resolve("ab").status().message()), HasSubstr("ambiguous"));
  EXPECT_TRUE(absl::IsNotFound(resolve("zz").status()));
}

}  // namespace
}  // namespace stitchlab::storage
