#include "server/metrics/prometheus_text.h"

#include <charconv>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace motionq::server::metrics {
namespace {

// Backslash and newline in HELP texts; also the double quote in label values.
void AppendEscaped(std::string& out, absl::string_view text, bool quote) {
  for (const char c : text) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '"' && quote) {
      out += "\\\"";
    } else {
      out += c;
    }
  }
}

std::string FormatDouble(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+Inf" : "-Inf";
  // The shortest text that reads back as the same double: "0.05", not "0.050000000000000003".
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

absl::string_view TypeName(PrometheusText::Type type) {
  switch (type) {
    case PrometheusText::Type::kCounter:
      return "counter";
    case PrometheusText::Type::kGauge:
      return "gauge";
    case PrometheusText::Type::kHistogram:
      return "histogram";
  }
  return "untyped";
}

}  // namespace

std::string FormatBound(double bound) {
  if (std::isinf(bound)) return "+Inf";
  // The shortest fixed form that reads back as the same double: "0.005", "300", as Prometheus
  // clients spell their buckets.
  char buffer[400];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), bound, std::chars_format::fixed);
  return std::string(buffer, result.ptr);
}

void PrometheusText::Family(absl::string_view name, Type type, absl::string_view help) {
  absl::StrAppend(&text_, "# HELP ", name, " ");
  AppendEscaped(text_, help, /*quote=*/false);
  absl::StrAppend(&text_, "\n# TYPE ", name, " ", TypeName(type), "\n");
}

void PrometheusText::Name(absl::string_view name, std::initializer_list<Label> labels,
                          const Label* extra) {
  absl::StrAppend(&text_, name);
  if (labels.size() == 0 && extra == nullptr) return;
  text_ += '{';
  bool first = true;
  const auto append = [&](const Label& label) {
    if (!first) text_ += ',';
    first = false;
    absl::StrAppend(&text_, label.first, "=\"");
    AppendEscaped(text_, label.second, /*quote=*/true);
    text_ += '"';
  };
  for (const Label& label : labels) append(label);
  if (extra != nullptr) append(*extra);
  text_ += '}';
}

void PrometheusText::Sample(absl::string_view name, std::initializer_list<Label> labels,
                            double value) {
  Name(name, labels, nullptr);
  absl::StrAppend(&text_, " ", FormatDouble(value), "\n");
}

void PrometheusText::Sample(absl::string_view name, std::initializer_list<Label> labels,
                            std::uint64_t value) {
  Name(name, labels, nullptr);
  absl::StrAppend(&text_, " ", value, "\n");
}

void PrometheusText::Sample(absl::string_view name, std::initializer_list<Label> labels,
                            Label extra, std::uint64_t value) {
  Name(name, labels, &extra);
  absl::StrAppend(&text_, " ", value, "\n");
}

}  // namespace motionq::server::metrics
