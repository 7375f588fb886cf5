#include "common/logging.h"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <memory>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/json_escape.h"
#include "spdlog/pattern_formatter.h"
#include "spdlog/spdlog.h"

namespace stitchlab {
namespace {

thread_local std::string t_job;
thread_local int t_attempt = 0;

std::string UtcTimestamp(spdlog::log_clock::time_point time) {
  const auto since_epoch = time.time_since_epoch();
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(since_epoch);
  const int millis = static_cast<int>(
      std::chrono::duration_cast<std::chrono::milliseconds>(since_epoch - seconds).count());
  const std::time_t t = seconds.count();
  std::tm utc{};
  gmtime_r(&t, &utc);
  return absl::StrFormat("%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900, utc.tm_mon + 1,
                         utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, millis);
}

class JsonFormatter final : public spdlog::formatter {
 public:
  explicit JsonFormatter(std::string process) : process_(std::move(process)), pid_(getpid()) {}

  void format(const spdlog::details::log_msg& msg, spdlog::memory_buf_t& dest) override {
    std::string line = absl::StrCat("{\"ts\":\"", UtcTimestamp(msg.time), "\",\"level\":\"");
    const auto level = spdlog::level::to_string_view(msg.level);
    line.append(level.data(), level.size());
    line += "\",\"process\":\"";
    AppendJsonEscaped(process_, line);
    absl::StrAppend(&line, "\",\"pid\":", pid_, ",\"msg\":\"");
    AppendJsonEscaped(std::string_view(msg.payload.data(), msg.payload.size()), line);
    line += '"';
    if (!t_job.empty()) {
      line += ",\"job\":\"";
      AppendJsonEscaped(t_job, line);
      absl::StrAppend(&line, "\",\"attempt\":", t_attempt);
    }
    line += "}\n";
    dest.append(line.data(), line.data() + line.size());
  }

  std::unique_ptr<spdlog::formatter> clone() const override {
    return std::make_unique<JsonFormatter>(process_);
  }

 private:
  std::string process_;
  int pid_;
};

// spdlog's default layout with the job context before the message.
class ContextFlag final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg&, const std::tm&,
              spdlog::memory_buf_t& dest) override {
    if (t_job.empty()) return;
    const std::string prefix = absl::StrCat("[job ", t_job, "#", t_attempt, "] ");
    dest.append(prefix.data(), prefix.data() + prefix.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<ContextFlag>();
  }
};

}  // namespace

absl::StatusOr<LogFormat> ParseLogFormat(std::string_view name) {
  if (name == "text") return LogFormat::kText;
  if (name == "json") return LogFormat::kJson;
  return absl::InvalidArgumentError(
      absl::StrCat("--log-format: expected 'text' or 'json', got '", std::string(name), "'"));
}

void ConfigureLogging(LogFormat format, std::string process) {
  if (format == LogFormat::kJson) {
    spdlog::set_formatter(std::make_unique<JsonFormatter>(std::move(process)));
    return;
  }
  auto text = std::make_unique<spdlog::pattern_formatter>();
  text->add_flag<ContextFlag>('*').set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%^%l%$] %*%v");
  spdlog::set_formatter(std::move(text));
}

ScopedLogContext::ScopedLogContext(std::string job_id, int attempt)
    : saved_job_(std::move(t_job)), saved_attempt_(t_attempt) {
  t_job = std::move(job_id);
  t_attempt = attempt;
}

ScopedLogContext::~ScopedLogContext() {
  t_job = std::move(saved_job_);
  t_attempt = saved_attempt_;
}

}  // namespace stitchlab
