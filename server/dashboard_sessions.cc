#include "server/dashboard_sessions.h"

#include <openssl/rand.h>

#include <cstdlib>

#include "absl/strings/escaping.h"

namespace stitchlab::server {

std::string RandomHex32() {
  unsigned char bytes[32];
  if (RAND_bytes(bytes, sizeof(bytes)) != 1) std::abort();  // no entropy: nothing is safe
  return absl::BytesToHexString(
      absl::string_view(reinterpret_cast<const char*>(bytes), sizeof(bytes)));
}

DashboardSession DashboardSessions::Create(Role role) {
  DashboardSession session{RandomHex32(), RandomHex32(), role, clock_->NowMs() + lifetime_ms_};
  absl::MutexLock lock(&mu_);
  const int64_t now = clock_->NowMs();
  for (auto it = sessions_.begin(); it != sessions_.end();) {
    it = it->second.expires_ms < now ? sessions_.erase(it) : std::next(it);
  }
  sessions_[session.id] = session;
  return session;
}

std::optional<DashboardSession> DashboardSessions::Find(const std::string& id) {
  absl::MutexLock lock(&mu_);
  auto it = sessions_.find(id);
  if (it == sessions_.end()) return std::nullopt;
  if (it->second.expires_ms < clock_->NowMs()) {
    sessions_.erase(it);
    return std::nullopt;
  }
  return it->second;
}

void DashboardSessions::Remove(const std::string& id) {
  absl::MutexLock lock(&mu_);
  sessions_.erase(id);
}

}  // namespace stitchlab::server
