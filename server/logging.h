// motionq-server's log: spdlog lines on stderr, as text (the default, for people) or, with
// --log-format json, one JSON object per line for container log collectors (Docker, Loki,
// Fluent Bit, Cloud Logging):
//
//   {"time":"2026-12-14T10:00:00.123456Z","level":"info","message":"listening on ..."}
//   {"time":"...","level":"info","message":"rpc","method":"/motionq.v1.QueryService/SearchById",
//    "code":"OK","duration_us":182,"peer":"ipv4:127.0.0.1:53422"}
//
// time is UTC with microseconds; level is spdlog's name (trace, debug, info, warning, error,
// critical). RPC lines (server/rpc_log.h) carry their fields as keys of their own in JSON and as
// "rpc method=... code=... latency_us=... peer=..." in text.
//
// Thread safety: ConfigureLogging once, before the server starts; LogRpc from any thread.
#ifndef MOTIONQ_SERVER_LOGGING_H_
#define MOTIONQ_SERVER_LOGGING_H_

#include <spdlog/common.h>
#include <spdlog/formatter.h>

#include <cstdint>
#include <memory>

#include "absl/strings/string_view.h"

namespace motionq::server {

enum class LogFormat { kText, kJson };

// Makes the default logger write to `sink` in `format`, at `level`.
void ConfigureLogging(LogFormat format, spdlog::sink_ptr sink, spdlog::level::level_enum level);

// One JSON object per message; see the file comment.
class JsonLogFormatter final : public spdlog::formatter {
 public:
  void format(const spdlog::details::log_msg& message, spdlog::memory_buf_t& out) override;
  std::unique_ptr<spdlog::formatter> clone() const override;
};

struct RpcLogRecord {
  absl::string_view method;  // "/motionq.v1.QueryService/SearchById"
  absl::string_view code;    // "OK", "NOT_FOUND", ..., or "ABANDONED"
  std::int64_t duration_us = 0;
  absl::string_view peer;  // gRPC's form, e.g. "ipv4:127.0.0.1:53422"
};

// Logs one RPC line on the default logger in the configured format.
void LogRpc(spdlog::level::level_enum level, const RpcLogRecord& record);

// Appends `text` to `out` as the inside of a JSON string (quotes, backslashes and control
// characters escaped).
void AppendJsonEscaped(absl::string_view text, spdlog::memory_buf_t& out);

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_LOGGING_H_
