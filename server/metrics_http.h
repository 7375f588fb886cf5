#pragma once

#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "absl/status/statusor.h"

namespace httplib {
class Server;
}

namespace stitchlab::server {

// A small HTTP endpoint for operators: GET /metrics answers `render()` as Prometheus text,
// GET /healthz answers "ok". Serves on its own threads; `render` must be thread-safe and
// outlive the server.
class MetricsHttpServer {
 public:
  using Render = std::function<absl::StatusOr<std::string>()>;

  // `listen` is HOST:PORT; port 0 picks a free one.
  static absl::StatusOr<std::unique_ptr<MetricsHttpServer>> Start(const std::string& listen,
                                                                  Render render);
  ~MetricsHttpServer();

  // "HOST:PORT", with the port actually bound.
  const std::string& address() const { return address_; }

 private:
  MetricsHttpServer() = default;

  std::unique_ptr<httplib::Server> http_;
  std::thread thread_;
  std::string address_;
};

}  // namespace stitchlab::server
