#include "server/auth.h"

#include <openssl/crypto.h>

#include <fstream>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "rpc/grpc_status.h"

namespace stitchlab::server {

const char* RoleName(Role role) {
  switch (role) {
    case Role::kUser:
      return "user";
    case Role::kWorker:
      return "worker";
    case Role::kAdmin:
      return "admin";
  }
  return "?";
}

absl::StatusOr<TokenTable> TokenTable::Load(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("tokens file ", path, " cannot be read"));
  std::stringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path);
}

absl::StatusOr<TokenTable> TokenTable::Parse(const std::string& text, const std::string& origin) {
  TokenTable table;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    line = absl::StripAsciiWhitespace(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    std::vector<std::string> fields =
        absl::StrSplit(line, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    const std::string where = absl::StrCat(origin, ":", line_number, ": ");
    if (fields.size() < 2) return absl::InvalidArgumentError(where + "expected ROLE TOKEN [NAME]");
    Role role;
    if (fields[0] == "user") {
      role = Role::kUser;
    } else if (fields[0] == "worker") {
      role = Role::kWorker;
    } else if (fields[0] == "admin") {
      role = Role::kAdmin;
    } else {
      return absl::InvalidArgumentError(
          absl::StrCat(where, "role '", fields[0], "' is not user, worker or admin"));
    }
    if (fields[1].size() < 16) {
      return absl::InvalidArgumentError(where + "token: must be at least 16 characters");
    }
    if (!table.roles_.emplace(fields[1], role).second) {
      return absl::InvalidArgumentError(where + "token listed twice");
    }
  }
  if (table.roles_.empty()) return absl::InvalidArgumentError(origin + ": no tokens");
  return table;
}

std::optional<Role> TokenTable::RoleOf(const std::string& token) const {
  // Constant-time comparison against every entry: no early exit reveals a prefix.
  std::optional<Role> found;
  for (const auto& [known, role] : roles_) {
    if (known.size() == token.size() &&
        CRYPTO_memcmp(known.data(), token.data(), token.size()) == 0) {
      found = role;
    }
  }
  return found;
}

absl::StatusOr<Role> CallerRole(const grpc::ServerContextBase& context, const TokenTable& tokens) {
  const auto& metadata = context.client_metadata();
  auto it = metadata.find("authorization");
  if (it == metadata.end()) return absl::UnauthenticatedError("missing bearer token");
  std::string value(it->second.data(), it->second.size());
  if (!absl::StartsWith(value, "Bearer ")) {
    return absl::UnauthenticatedError("authorization metadata must read 'Bearer TOKEN'");
  }
  std::optional<Role> role = tokens.RoleOf(value.substr(7));
  if (!role) return absl::UnauthenticatedError("unknown bearer token");
  return *role;
}

grpc::Status Authorize(const grpc::ServerContextBase& context, const TokenTable& tokens,
                       std::initializer_list<Role> allowed) {
  absl::StatusOr<Role> role = CallerRole(context, tokens);
  if (!role.ok()) return ToGrpc(role.status());
  if (*role == Role::kAdmin) return grpc::Status::OK;
  for (Role r : allowed) {
    if (r == *role) return grpc::Status::OK;
  }
  return grpc::Status(grpc::StatusCode::PERMISSION_DENIED,
                      absl::StrCat("the ", RoleName(*role), " role may not call this method"));
}

}  // namespace stitchlab::server
