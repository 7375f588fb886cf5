#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "common/clock.h"
#include "server/auth.h"

namespace stitchlab::server {

// A signed-in browser: the role of the token it signed in with, and the token every request
// that changes state must carry (the CSRF token, rendered into the pages' forms).
struct DashboardSession {
  std::string id;    // the cookie's value: 32 random bytes, hex
  std::string csrf;  // 32 random bytes, hex
  Role role = Role::kUser;
  int64_t expires_ms = 0;
};

// Sessions of the dashboard, in memory (a coordinator restart signs everyone out). Ids and
// CSRF tokens come from OpenSSL's RAND_bytes. Thread-safe.
class DashboardSessions {
 public:
  // `clock` must outlive the store.
  DashboardSessions(const Clock* clock, int64_t lifetime_ms)
      : clock_(clock), lifetime_ms_(lifetime_ms) {}

  DashboardSession Create(Role role);
  // The live session with this id; expired ones are dropped.
  std::optional<DashboardSession> Find(const std::string& id);
  void Remove(const std::string& id);

 private:
  const Clock* clock_;
  const int64_t lifetime_ms_;
  absl::Mutex mu_;
  std::map<std::string, DashboardSession> sessions_ ABSL_GUARDED_BY(mu_);
};

// 32 random bytes as 64 hex digits.
std::string RandomHex32();

}  // namespace stitchlab::server
