#include "server/security.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "util/status.h"

namespace motionq::server {

absl::StatusOr<std::unique_ptr<ServerSecurity>> ServerSecurity::Create(
    std::string_view listen, const SecurityOptions& options) {
  std::unique_ptr<ServerSecurity> security(new ServerSecurity());
  const bool tls = options.tls.enabled();
  const bool tokens = !options.tokens_file.empty();
  MOTIONQ_RETURN_IF_ERROR(CheckTransportPolicy(listen, tls, tokens, options.insecure));
  MOTIONQ_ASSIGN_OR_RETURN(security->credentials_, MakeServerCredentials(options.tls));
  if (tokens) {
    std::string permission_warning;
    MOTIONQ_ASSIGN_OR_RETURN(TokenTable table,
                             ReadTokensFile(options.tokens_file, &permission_warning));
    security->tokens_ = std::make_unique<TokenTable>(std::move(table));
    if (!permission_warning.empty()) security->warnings_.push_back(permission_warning);
  }
  security->description_ = DescribeTransport(listen, options.tls, tokens);
  if (tokens) {
    absl::StrAppend(&security->description_, " (", security->tokens_->size(), " tokens)");
  }
  if (!IsLoopbackAddress(listen) && !(tls && tokens)) {
    std::vector<absl::string_view> risks;
    if (!tls) risks.push_back("anyone on the network path can read the traffic");
    if (!tokens) risks.push_back("anyone who reaches the port can call every method");
    security->warnings_.push_back(
        absl::StrCat("--insecure: serving ", std::string(listen), " without ",
                     !tls && !tokens ? "TLS and tokens" : (!tls ? "TLS" : "tokens"), ": ",
                     absl::StrJoin(risks, "; ")));
  }
  return security;
}

}  // namespace motionq::server
