#pragma once

#include <string>
#include <thread>

#include "absl/status/statusor.h"

namespace httplib {
class Server;
}

namespace stitchlab::server {

// Binds an HTTP server (the operators' metrics endpoint, the dashboard) to `listen`
// ("HOST:PORT"; port 0 picks a free one; "[::1]:PORT" for IPv6), runs its accept loop on
// `*thread` and returns once it accepts, with "HOST:PORT" as bound. Errors name `flag`
// ("--metrics-listen: cannot listen on ..."). `server` must outlive the thread; stop() it and
// join the thread to end.
absl::StatusOr<std::string> ListenInBackground(httplib::Server& server, const std::string& listen,
                                               const std::string& flag, std::thread* thread);

}  // namespace stitchlab::server
