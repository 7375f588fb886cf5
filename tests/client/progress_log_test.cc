// What `sweep watch` and `demo` write: a live line on a terminal; in a log, a line per job state
// change plus at most one line per running job every 30 s.
#include "client/progress_log.h"

#include <string>
#include <vector>

#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace stitchlab::client {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// A sweep of `total` jobs with `done` succeeded and, when `running` is not empty, that job leased
// at `step` of 1000.
v1::SweepStatus Status(int total, int done, const std::string& running = "", int step = 0) {
  v1::SweepStatus status;
  v1::SweepCounts* c = status.mutable_sweep()->mutable_counts();
  c->set_total(total);
  c->set_succeeded(done);
  c->set_leased(running.empty() ? 0 : 1);
  c->set_ready(total - done - c->leased());
  if (!running.empty()) {
    v1::Job* job = status.add_active_jobs();
    job->set_id(running);
    job->set_kind(v1::JOB_KIND_TRAIN);
    job->mutable_progress()->set_step(step);
    job->mutable_progress()->set_total_steps(1000);
    job->mutable_progress()->set_loss(0.5);
  }
  status.set_eta_seconds(100);
  return status;
}

std::vector<std::string> Lines(const std::string& text) {
  return absl::StrSplit(text, '\n', absl::SkipEmpty());
}

TEST(ProgressLogTest, PlainWritesStateChangesAndARunningJobEvery30Seconds) {
  ProgressLog log(ProgressMode::kPlain);
  const absl::Time t0 = absl::FromUnixSeconds(1000);
  std::string out;
  // One update a second: a job waits, runs for 95 s with a new step each second, succeeds,
  // and the next one runs for 10 s.
  out += log.Update(Status(2, 0), t0);
  for (int s = 1; s <= 95; ++s) {
    out += log.Update(Status(2, 0, "aaaaaaaaaaaaaaaa", s * 10), t0 + absl::Seconds(s));
  }
  out += log.Update(Status(2, 1), t0 + absl::Seconds(96));
  for (int s = 97; s <= 107; ++s) {
    out += log.Update(Status(2, 1, "bbbbbbbbbbbbbbbb", s), t0 + absl::Seconds(s));
  }
  out += log.Update(Status(2, 2), t0 + absl::Seconds(108));
  out += log.Finish();
  const std::vector<std::string> lines = Lines(out);
  // 5 state changes (waiting, a runs, a done, b runs, b done) + a's lines at 31, 61, 91 s.
  ASSERT_EQ(lines.size(), 8u) << out;
  EXPECT_THAT(lines[0], StartsWith("[------------------------] 0/2 done  0 running  2 waiting"));
  EXPECT_THAT(lines[1], HasSubstr("1 running  1 waiting  | aaaaaaaa step 10/1000"));
  EXPECT_EQ(lines[2], "  aaaaaaaa train step 310/1000 loss 0.5");
  EXPECT_EQ(lines[3], "  aaaaaaaa train step 610/1000 loss 0.5");
  EXPECT_EQ(lines[4], "  aaaaaaaa train step 910/1000 loss 0.5");
  EXPECT_THAT(lines[5], StartsWith("[############------------] 1/2 done"));
  EXPECT_THAT(lines[6], HasSubstr("| bbbbbbbb step 97/1000"));
  EXPECT_THAT(lines[7], StartsWith("[########################] 2/2 done"));
  EXPECT_EQ(out.find('\r'), std::string::npos);
}

TEST(ProgressLogTest, TtyRedrawsOneLineAndNoneWritesNothing) {
  ProgressLog tty(ProgressMode::kTty), none(ProgressMode::kNone);
  const absl::Time t0 = absl::FromUnixSeconds(1000);
  std::string drawn, silent;
  for (int s = 0; s < 5; ++s) {
    drawn += tty.Update(Status(2, 0, "aaaaaaaaaaaaaaaa", s), t0 + absl::Seconds(s));
    silent += none.Update(Status(2, 0, "aaaaaaaaaaaaaaaa", s), t0 + absl::Seconds(s));
  }
  EXPECT_THAT(drawn, StartsWith("\r\033[K[---"));
  EXPECT_THAT(drawn, HasSubstr("\r\033[K[------------------------] 0/2 done  1 running  1 waiting"
                               "  | aaaaaaaa step 4/1000"));
  EXPECT_EQ(drawn.find('\n'), std::string::npos);
  EXPECT_EQ(tty.Finish(), "\n");
  EXPECT_EQ(silent + none.Finish(), "");
}

TEST(ProgressLogTest, AutoFollowsTheTerminalAndBadNamesAreRefused) {
  EXPECT_EQ(*ParseProgressMode("auto", true), ProgressMode::kTty);
  EXPECT_EQ(*ParseProgressMode("auto", false), ProgressMode::kPlain);
  EXPECT_EQ(*ParseProgressMode("plain", true), ProgressMode::kPlain);
  EXPECT_EQ(*ParseProgressMode("tty", false), ProgressMode::kTty);
  EXPECT_EQ(*ParseProgressMode("none", true), ProgressMode::kNone);
  const absl::StatusOr<ProgressMode> bad = ParseProgressMode("fancy", true);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr("--progress: 'fancy'"));
}

}  // namespace
}  // namespace stitchlab::client
