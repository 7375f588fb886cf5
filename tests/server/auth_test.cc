#include "server/auth.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/coordinator.h"

namespace stitchlab::server {
namespace {

using ::testing::HasSubstr;

TEST(TokenTableTest, ParsesRolesAndIgnoresComments) {
  auto table = TokenTable::Parse(
      "# lab tokens\nuser aaaaaaaaaaaaaaaa alice\n\nworker bbbbbbbbbbbbbbbb  # cluster\n"
      "admin cccccccccccccccc\n",
      "tokens");
  ASSERT_TRUE(table.ok()) << table.status();
  EXPECT_EQ(table->size(), 3u);
  EXPECT_EQ(table->RoleOf("aaaaaaaaaaaaaaaa"), Role::kUser);
  EXPECT_EQ(table->RoleOf("bbbbbbbbbbbbbbbb"), Role::kWorker);
  EXPECT_EQ(table->RoleOf("cccccccccccccccc"), Role::kAdmin);
  EXPECT_EQ(table->RoleOf("aaaaaaaaaaaaaaab"), std::nullopt);
  EXPECT_EQ(table->RoleOf(""), std::nullopt);
}

TEST(TokenTableTest, ErrorsNameFileLineAndProblem) {
  auto role = TokenTable::Parse("user aaaaaaaaaaaaaaaa\nroot bbbbbbbbbbbbbbbb\n", "t.txt");
  ASSERT_FALSE(role.ok());
  EXPECT_THAT(std::string(role.status().message()), HasSubstr("t.txt:2: role 'root'"));
  auto short_token = TokenTable::Parse("user abc\n", "t.txt");
  EXPECT_THAT(std::string(short_token.status().message()), HasSubstr("t.txt:1: token: must be"));
  auto twice = TokenTable::Parse("user aaaaaaaaaaaaaaaa\nadmin aaaaaaaaaaaaaaaa\n", "t.txt");
  EXPECT_THAT(std::string(twice.status().message()), HasSubstr("t.txt:2: token listed twice"));
  EXPECT_FALSE(TokenTable::Parse("# nothing\n", "t.txt").ok());
  EXPECT_FALSE(TokenTable::Load("/nonexistent/tokens").ok());
}

TEST(LoopbackTest, OnlyLoopbackHostsAreLoopback) {
  EXPECT_TRUE(IsLoopbackAddress("127.0.0.1:0"));
  EXPECT_TRUE(IsLoopbackAddress("localhost:7070"));
  EXPECT_TRUE(IsLoopbackAddress("[::1]:7070"));
  EXPECT_FALSE(IsLoopbackAddress("0.0.0.0:7070"));
  EXPECT_FALSE(IsLoopbackAddress("10.0.0.5:7070"));
}

}  // namespace
}  // namespace stitchlab::server
