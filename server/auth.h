#pragma once

#include <initializer_list>
#include <map>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "grpcpp/server_context.h"

namespace stitchlab::server {

enum class Role { kUser, kWorker, kAdmin };

const char* RoleName(Role role);

// Bearer tokens and their roles, read from a file of lines `ROLE TOKEN [NAME]` (`#` starts a
// comment; ROLE is user, worker or admin). Immutable after loading; thread-safe.
class TokenTable {
 public:
  static absl::StatusOr<TokenTable> Load(const std::string& path);
  static absl::StatusOr<TokenTable> Parse(const std::string& text, const std::string& origin);

  std::optional<Role> RoleOf(const std::string& token) const;
  size_t size() const { return roles_.size(); }

 private:
  std::map<std::string, Role> roles_;
};

// The role of the call's bearer token: UNAUTHENTICATED without a known token.
absl::StatusOr<Role> CallerRole(const grpc::ServerContextBase& context, const TokenTable& tokens);

// OK when the call carries `authorization: Bearer T` and T's role is one of `allowed` (admin is
// always allowed). UNAUTHENTICATED without a known token, PERMISSION_DENIED for a wrong role.
// Tokens never appear in the returned messages.
grpc::Status Authorize(const grpc::ServerContextBase& context, const TokenTable& tokens,
                       std::initializer_list<Role> allowed);

}  // namespace stitchlab::server

// In a service method: returns the refusal unless the caller's role may call it. The service
// defines `grpc::Status Allow(context) const` with the roles its methods accept.
#define STITCHLAB_ALLOW(context) \
  if (grpc::Status denied = Allow(context); !denied.ok()) return denied
