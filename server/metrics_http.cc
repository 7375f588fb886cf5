#include "server/metrics_http.h"

#include "absl/strings/str_cat.h"
#include "httplib.h"
#include "server/http_listen.h"
#include "spdlog/spdlog.h"

namespace stitchlab::server {

absl::StatusOr<std::unique_ptr<MetricsHttpServer>> MetricsHttpServer::Start(
    const std::string& listen, Render render) {
  std::unique_ptr<MetricsHttpServer> server(new MetricsHttpServer());
  server->http_ = std::make_unique<httplib::Server>();
  server->http_->Get("/metrics", [render](const httplib::Request&, httplib::Response& response) {
    absl::StatusOr<std::string> text = render();
    if (!text.ok()) {
      response.status = 503;
      response.set_content(std::string(text.status().message()) + "\n", "text/plain");
      return;
    }
    response.set_content(*text, "text/plain; version=0.0.4; charset=utf-8");
  });
  server->http_->Get("/healthz", [](const httplib::Request&, httplib::Response& response) {
    response.set_content("ok\n", "text/plain");
  });
  absl::StatusOr<std::string> address =
      ListenInBackground(*server->http_, listen, "--metrics-listen", &server->thread_);
  if (!address.ok()) return address.status();
  server->address_ = *std::move(address);
  return server;
}

MetricsHttpServer::~MetricsHttpServer() {
  if (http_) http_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace stitchlab::server
