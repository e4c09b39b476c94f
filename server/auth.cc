#include "server/auth.h"

#include <openssl/crypto.h>
#include <openssl/sha.h>
#include <sys/stat.h>

#include "absl/strings/ascii.h"
#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "util/file.h"

namespace motionq::server {
namespace {

using Digest = std::array<unsigned char, 32>;

Digest Sha256(std::string_view bytes) {
  Digest digest;
  SHA256(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), digest.data());
  return digest;
}

bool IsTokenChar(char c) { return c > ' ' && c < 0x7f && c != '#'; }

constexpr absl::string_view kBearer = "bearer ";

}  // namespace

std::string_view RoleName(Role role) { return role == Role::kWrite ? "write" : "read"; }

absl::StatusOr<TokenTable> TokenTable::Parse(std::string_view text_in, std::string_view source_in) {
  const absl::string_view text(text_in.data(), text_in.size());
  const absl::string_view source(source_in.data(), source_in.size());
  TokenTable table;
  std::vector<int> line_of;  // line of each entry, for duplicate messages
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    const auto where = [&] { return absl::StrCat(source, ":", line_number, ": "); };
    if (const auto hash = line.find('#'); hash != absl::string_view::npos) {
      line = line.substr(0, hash);
    }
    if (absl::EndsWith(line, "\r")) line.remove_suffix(1);
    const std::vector<absl::string_view> fields =
        absl::StrSplit(line, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (fields.empty()) continue;
    if (fields.size() != 2) {
      return absl::InvalidArgumentError(absl::StrCat(
          where(), "expected \"TOKEN ROLE\" (2 fields), got ", fields.size(), " fields"));
    }
    const absl::string_view token = fields[0];
    if (token.size() < kMinTokenLength || token.size() > kMaxTokenLength) {
      return absl::InvalidArgumentError(absl::StrCat(where(), "token is ", token.size(),
                                                     " characters long, expected ", kMinTokenLength,
                                                     " to ", kMaxTokenLength));
    }
    for (const char c : token) {
      if (!IsTokenChar(c)) {
        return absl::InvalidArgumentError(
            absl::StrCat(where(), "token holds a character that is not printable ASCII"));
      }
    }
    Role role;
    if (absl::EqualsIgnoreCase(fields[1], "read")) {
      role = Role::kRead;
    } else if (absl::EqualsIgnoreCase(fields[1], "write")) {
      role = Role::kWrite;
    } else {
      return absl::InvalidArgumentError(absl::StrCat(where(), "expected role read or write, got \"",
                                                     absl::CHexEscape(fields[1].substr(0, 32)),
                                                     "\""));
    }
    const Digest digest = Sha256({token.data(), token.size()});
    for (std::size_t i = 0; i < table.entries_.size(); ++i) {
      if (table.entries_[i].digest == digest) {
        return absl::InvalidArgumentError(
            absl::StrCat(where(), "duplicate token (also on line ", line_of[i], ")"));
      }
    }
    table.entries_.push_back({digest, role});
    line_of.push_back(line_number);
  }
  if (table.entries_.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": no tokens (expected lines of \"TOKEN read|write\")"));
  }
  return table;
}

std::optional<Role> TokenTable::RoleOf(std::string_view token) const {
  const Digest digest = Sha256(token);
  // No early exit: every entry is compared, each in constant time.
  int found = -1;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const bool equal = CRYPTO_memcmp(digest.data(), entries_[i].digest.data(), digest.size()) == 0;
    found = equal ? static_cast<int>(i) : found;
  }
  if (found < 0) return std::nullopt;
  return entries_[found].role;
}

absl::StatusOr<TokenTable> ReadTokensFile(const std::string& path,
                                          std::string* permission_warning) {
  absl::StatusOr<std::string> text = ReadFile(path);
  if (!text.ok()) {
    return absl::Status(text.status().code(),
                        absl::StrCat("tokens file ", text.status().message()));
  }

  if (permission_warning != nullptr) {
    permission_warning->clear();
    struct stat info;
    if (::stat(path.c_str(), &info) == 0 && (info.st_mode & 077) != 0) {
      *permission_warning = absl::StrFormat(
          "tokens file %s is accessible by group or others (mode %04o); run chmod 600 on it", path,
          info.st_mode & 07777);
    }
  }
  return TokenTable::Parse(*text, path);
}

grpc::Status Authorize(const grpc::ServerContextBase& context, const TokenTable& tokens,
                       Role required) {
  const auto& metadata = context.client_metadata();
  const auto header = metadata.find("authorization");
  if (header == metadata.end()) {
    return {grpc::StatusCode::UNAUTHENTICATED, "missing \"authorization: Bearer TOKEN\" metadata"};
  }
  if (metadata.count("authorization") != 1) {
    return {grpc::StatusCode::UNAUTHENTICATED, "more than one authorization header"};
  }
  const absl::string_view value(header->second.data(), header->second.size());
  if (value.size() <= kBearer.size() ||
      !absl::EqualsIgnoreCase(value.substr(0, kBearer.size()), kBearer)) {
    return {grpc::StatusCode::UNAUTHENTICATED, "authorization metadata must be \"Bearer TOKEN\""};
  }
  const absl::string_view token = value.substr(kBearer.size());
  const std::optional<Role> role = tokens.RoleOf({token.data(), token.size()});
  if (!role) return {grpc::StatusCode::UNAUTHENTICATED, "unknown token"};
  if (required == Role::kWrite && *role != Role::kWrite) {
    return {grpc::StatusCode::PERMISSION_DENIED, "this call needs a write token"};
  }
  return grpc::Status::OK;
}

}  // namespace motionq::server
