#pragma once

#include <string>
#include <string_view>

#include "absl/status/statusor.h"

namespace stitchlab {

enum class LogFormat { kText, kJson };

// "text" or "json"; the error names the flag.
absl::StatusOr<LogFormat> ParseLogFormat(std::string_view name);

// Sets the format of every spdlog line of this process. JSON lines are one object each:
//   {"ts":"2026-12-14T22:10:54.123Z","level":"info","process":"stitchlab-worker","pid":42,
//    "msg":"...","job":"9f2c...","attempt":2}
// with "job" and "attempt" present while the logging thread is inside a ScopedLogContext.
// Text lines keep spdlog's default layout, prefixed with "[job ID#ATTEMPT] " in a context.
void ConfigureLogging(LogFormat format, std::string process);

// Names the job (and attempt) the current thread works for, in every log line it writes until
// destroyed. Nests: the innermost context wins, the outer one is restored.
class ScopedLogContext {
 public:
  ScopedLogContext(std::string job_id, int attempt);
  ~ScopedLogContext();
  ScopedLogContext(const ScopedLogContext&) = delete;
  ScopedLogContext& operator=(const ScopedLogContext&) = delete;

 private:
  std::string saved_job_;
  int saved_attempt_;
};

}  // namespace stitchlab
