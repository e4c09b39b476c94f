// Bearer-token authentication and role-based authorisation for motionq-server.
//
// Tokens file: one "TOKEN ROLE" pair per line, ROLE is `read` or `write` (write implies read).
// '#' starts a comment that runs to the end of the line (so tokens cannot contain '#'); blank
// lines and CRLF line ends are accepted. A token is 16 to 512 printable ASCII characters without
// spaces (it travels in an HTTP/2 header). Errors name the file and line, never the token.
//
// Clients send `authorization: Bearer TOKEN` metadata. A call with no, malformed or unknown
// token fails with UNAUTHENTICATED; a read token on a call that needs write fails with
// PERMISSION_DENIED. Tokens are compared by their SHA-256 digests with a constant-time compare
// over every known token, so timing reveals neither a token nor which one matched. Tokens never
// appear in logs or status messages.
//
// TokenTable is immutable after construction and safe to share between threads.
#ifndef MOTIONQ_SERVER_AUTH_H_
#define MOTIONQ_SERVER_AUTH_H_

#include <grpcpp/server_context.h>
#include <grpcpp/support/status.h>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace motionq::server {

enum class Role { kRead, kWrite };

std::string_view RoleName(Role role);  // "read", "write"

inline constexpr std::size_t kMinTokenLength = 16;
inline constexpr std::size_t kMaxTokenLength = 512;

class TokenTable {
 public:
  // `source` names the text in error messages ("<source>:<line>: ...").
  static absl::StatusOr<TokenTable> Parse(std::string_view text, std::string_view source);

  // The role `token` grants, or nullopt for an unknown token.
  std::optional<Role> RoleOf(std::string_view token) const;

  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    std::array<unsigned char, 32> digest;  // SHA-256 of the token
    Role role;
  };
  std::vector<Entry> entries_;
};

// Reads and parses a tokens file. When the file is readable or writable by group or others,
// `*permission_warning` (if not null) says so and how to fix it; otherwise it is cleared.
absl::StatusOr<TokenTable> ReadTokensFile(const std::string& path,
                                          std::string* permission_warning = nullptr);

// OK when the call's `authorization` metadata carries a token granting `required` (write
// grants read); UNAUTHENTICATED or PERMISSION_DENIED otherwise, with a message naming the
// problem but not the token.
grpc::Status Authorize(const grpc::ServerContextBase& context, const TokenTable& tokens,
                       Role required);

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_AUTH_H_
