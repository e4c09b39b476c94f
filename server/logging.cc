#include "server/logging.h"

#include <spdlog/logger.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <ctime>
#include <string>

#include "absl/strings/str_cat.h"

namespace motionq::server {
namespace {

// RPC records travel through spdlog under this logger name, their fields pre-rendered as JSON
// members, so the formatter can tell them from plain messages.
constexpr char kRpcLoggerName[] = "rpc";

// Set by ConfigureLogging for JSON output: a logger over the default logger's sinks.
std::shared_ptr<spdlog::logger>& JsonRpcLogger() {
  static auto* logger = new std::shared_ptr<spdlog::logger>();
  return *logger;
}

void Append(spdlog::memory_buf_t& out, absl::string_view text) {
  out.append(text.data(), text.data() + text.size());
}

}  // namespace

void AppendJsonEscaped(absl::string_view text, spdlog::memory_buf_t& out) {
  static constexpr char kHex[] = "0123456789abcdef";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out.push_back('\\');
      out.push_back(c);
    } else if (c == '\n') {
      Append(out, "\\n");
    } else if (c == '\t') {
      Append(out, "\\t");
    } else if (c == '\r') {
      Append(out, "\\r");
    } else if (byte < 0x20) {
      Append(out, "\\u00");
      out.push_back(kHex[byte >> 4]);
      out.push_back(kHex[byte & 0xf]);
    } else {
      out.push_back(c);
    }
  }
}

void JsonLogFormatter::format(const spdlog::details::log_msg& message, spdlog::memory_buf_t& out) {
  const auto since_epoch = message.time.time_since_epoch();
  const std::time_t seconds = std::chrono::duration_cast<std::chrono::seconds>(since_epoch).count();
  const auto micros =
      std::chrono::duration_cast<std::chrono::microseconds>(since_epoch).count() % 1000000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char time[80];  // room for any int the fields could hold
  std::snprintf(time, sizeof(time), "%04d-%02d-%02dT%02d:%02d:%02d.%06dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                static_cast<int>(micros));
  const absl::string_view payload(message.payload.data(), message.payload.size());
  const spdlog::string_view_t level = spdlog::level::to_string_view(message.level);
  Append(out, "{\"time\":\"");
  Append(out, time);
  Append(out, "\",\"level\":\"");
  Append(out, absl::string_view(level.data(), level.size()));
  if (absl::string_view(message.logger_name.data(), message.logger_name.size()) == kRpcLoggerName) {
    Append(out, "\",\"message\":\"rpc\",");
    Append(out, payload);
  } else {
    Append(out, "\",\"message\":\"");
    AppendJsonEscaped(payload, out);
    out.push_back('"');
  }
  Append(out, "}\n");
}

std::unique_ptr<spdlog::formatter> JsonLogFormatter::clone() const {
  return std::make_unique<JsonLogFormatter>();
}

void ConfigureLogging(LogFormat format, spdlog::sink_ptr sink, spdlog::level::level_enum level) {
  auto logger = std::make_shared<spdlog::logger>("motionq-server", sink);
  if (format == LogFormat::kJson) logger->set_formatter(std::make_unique<JsonLogFormatter>());
  logger->set_level(level);
  logger->flush_on(spdlog::level::info);
  if (format == LogFormat::kJson) {
    auto rpc = std::make_shared<spdlog::logger>(kRpcLoggerName, sink);
    rpc->set_level(level);
    rpc->flush_on(spdlog::level::info);
    JsonRpcLogger() = std::move(rpc);
  } else {
    JsonRpcLogger().reset();
  }
  spdlog::set_default_logger(std::move(logger));
}

void LogRpc(spdlog::level::level_enum level, const RpcLogRecord& record) {
  const std::shared_ptr<spdlog::logger>& json = JsonRpcLogger();
  if (json == nullptr) {
    spdlog::default_logger_raw()->log(level, "rpc method={} code={} latency_us={} peer={}",
                                      std::string_view(record.method.data(), record.method.size()),
                                      std::string_view(record.code.data(), record.code.size()),
                                      record.duration_us,
                                      std::string_view(record.peer.data(), record.peer.size()));
    return;
  }
  if (!json->should_log(level)) return;
  spdlog::memory_buf_t fields;
  Append(fields, "\"method\":\"");
  AppendJsonEscaped(record.method, fields);
  Append(fields, "\",\"code\":\"");
  AppendJsonEscaped(record.code, fields);
  Append(fields, absl::StrCat("\",\"duration_us\":", record.duration_us, ",\"peer\":\""));
  AppendJsonEscaped(record.peer, fields);
  fields.push_back('"');
  json->log(level, "{}", std::string_view(fields.data(), fields.size()));
}

}  // namespace motionq::server
