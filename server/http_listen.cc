#include "server/http_listen.h"

#include <chrono>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "httplib.h"
#include "spdlog/spdlog.h"

namespace stitchlab::server {

absl::StatusOr<std::string> ListenInBackground(httplib::Server& server, const std::string& listen,
                                               const std::string& flag, std::thread* thread) {
  const size_t colon = listen.rfind(':');
  int port = -1;
  if (colon == std::string::npos || !absl::SimpleAtoi(listen.substr(colon + 1), &port) ||
      port < 0 || port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, ": expected HOST:PORT, got '", listen, "'"));
  }
  std::string host = listen.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  int bound = port;
  if (port == 0) {
    bound = server.bind_to_any_port(host);  // the chosen port, or -1
  } else if (!server.bind_to_port(host, port)) {
    bound = -1;
  }
  if (bound <= 0) return absl::UnavailableError(absl::StrCat(flag, ": cannot listen on ", listen));
  *thread = std::thread([&server, flag] {
    if (!server.listen_after_bind()) spdlog::warn("{}: the HTTP server stopped unexpectedly", flag);
  });
  // stop() is a no-op until the accept loop runs, so an owner's destructor could otherwise hang.
  for (int waited = 0; !server.is_running() && waited < 5000; ++waited) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return absl::StrCat(listen.substr(0, colon), ":", bound);
}

}  // namespace stitchlab::server
