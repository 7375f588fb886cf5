#include "common/logging.h"

#include <sstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "spdlog/sinks/ostream_sink.h"
#include "spdlog/spdlog.h"

namespace stitchlab {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using ::testing::Not;

// Lines written through the default logger after ConfigureLogging.
std::string Capture(LogFormat format, const std::function<void()>& write) {
  std::ostringstream out;
  auto logger =
      std::make_shared<spdlog::logger>("", std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(logger);
  ConfigureLogging(format, "test-process");
  write();
  spdlog::set_default_logger(previous);
  return out.str();
}

TEST(LoggingTest, JsonLinesCarryTheJobContextAndEscapeTheMessage) {
  const std::string out = Capture(LogFormat::kJson, [] {
    spdlog::info("outside");
    {
      ScopedLogContext context("9f2c00aa", 2);
      spdlog::warn("quote \" backslash \\ newline \n tab \t bell \x07");
      {
        ScopedLogContext inner("inner", 1);
        spdlog::info("nested");
      }
      spdlog::info("restored");
    }
    spdlog::info("after");
  });
  std::vector<std::string> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u) << out;
  const std::string prefix =
      R"(\{"ts":"[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}\.[0-9]{3}Z",)";
  EXPECT_THAT(lines[0], MatchesRegex(prefix + R"("level":"info","process":"test-process",)"
                                              R"("pid":[0-9]+,"msg":"outside"\})"));
  EXPECT_THAT(lines[1], HasSubstr(R"("level":"warning")"));
  EXPECT_THAT(lines[1],
              HasSubstr(R"("msg":"quote \" backslash \\ newline \n tab \t bell \u0007")"));
  EXPECT_THAT(lines[1], HasSubstr(R"("job":"9f2c00aa","attempt":2})"));
  EXPECT_THAT(lines[2], HasSubstr(R"("msg":"nested","job":"inner","attempt":1})"));
  EXPECT_THAT(lines[3], HasSubstr(R"("msg":"restored","job":"9f2c00aa","attempt":2})"));
  EXPECT_THAT(lines[4], Not(HasSubstr("\"job\"")));
}

TEST(LoggingTest, TextLinesNameTheJobInAContext) {
  const std::string out = Capture(LogFormat::kText, [] {
    ScopedLogContext context("abc", 3);
    spdlog::info("hello");
  });
  EXPECT_THAT(out, HasSubstr("[info] [job abc#3] hello\n"));
}

TEST(LoggingTest, UnknownFormatNamesTheFlag) {
  EXPECT_TRUE(ParseLogFormat("json").ok());
  absl::StatusOr<LogFormat> bad = ParseLogFormat("xml");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr("--log-format"));
}

}  // namespace
}  // namespace stitchlab
