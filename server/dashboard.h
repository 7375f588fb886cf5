#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "absl/status/statusor.h"
#include "common/clock.h"
#include "server/auth.h"
#include "server/catalog.h"
#include "server/dashboard_cache.h"
#include "server/dashboard_reader.h"
#include "server/dashboard_report.h"
#include "server/dashboard_sessions.h"
#include "server/scheduler.h"
#include "storage/database.h"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace stitchlab::server {

struct DashboardOptions {
  std::string listen;     // HOST:PORT; port 0 picks a free one
  std::string cert_path;  // PEM certificate and key: HTTPS (the gRPC server's, --tls-cert)
  std::string key_path;
  int64_t lease_ms = 30'000;           // workers unseen for longer show as stale
  int64_t session_ms = 12 * 3600'000;  // a sign-in lasts this long
};

// The web dashboard (`stitchlabd --http-listen`): pages of sweeps, a sweep's results and
// figures, jobs, comparisons and workers, updated live by server-sent events.
//
// Who sees what: a browser signs in with a bearer token; `user` and `admin` tokens get a
// session (cookie HttpOnly, SameSite=Strict, Secure under TLS), `worker` tokens are refused.
// Every request but /login and /static needs a session; every POST needs the session's CSRF
// token; only admins may cancel or retry. Blobs follow the user service's rules
// (server/blob_transfer.h). The pieces all point into the coordinator, which outlives this.
class Dashboard {
 public:
  static absl::StatusOr<std::unique_ptr<Dashboard>> Start(const DashboardOptions& options,
                                                          Catalog* catalog, Scheduler* scheduler,
                                                          storage::Database* db,
                                                          const TokenTable* tokens,
                                                          const Clock* clock);
  ~Dashboard();

  // "HOST:PORT" actually bound.
  const std::string& address() const { return address_; }

 private:
  Dashboard(const DashboardOptions& options, Catalog* catalog, Scheduler* scheduler,
            storage::Database* db, const TokenTable* tokens, const Clock* clock);
  void Route();
  void Stream(const httplib::Request& request, httplib::Response& response,
              std::function<absl::StatusOr<std::string>()> payload);

  DashboardOptions options_;
  Catalog* catalog_;
  Scheduler* scheduler_;
  storage::Database* db_;
  const TokenTable* tokens_;
  const Clock* clock_;
  DashboardSessions sessions_;
  CatalogStudyReader reader_;
  DashboardCache cache_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> streams_{0};  // open event streams
  std::unique_ptr<httplib::Server> http_;
  std::thread thread_;
  std::string address_;
};

}  // namespace stitchlab::server
