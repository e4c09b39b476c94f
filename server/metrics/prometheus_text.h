// PrometheusText: builds a page in the Prometheus text exposition format (version 0.0.4), the
// format every Prometheus server and agent scrapes: per metric family a HELP and a TYPE line,
// then its samples "name{label="value",...} value". Label values and help texts are escaped
// as the format requires; values print as integers when they are whole, "+Inf", "-Inf" and
// "NaN" otherwise as the format spells them.
//
// Names are not checked: callers pass constant, valid metric and label names. Not
// thread-safe; one writer per page.
#ifndef MOTIONQ_SERVER_METRICS_PROMETHEUS_TEXT_H_
#define MOTIONQ_SERVER_METRICS_PROMETHEUS_TEXT_H_

#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>

#include "absl/strings/string_view.h"

namespace motionq::server::metrics {

using Label = std::pair<absl::string_view, absl::string_view>;

// The content type of the page.
inline constexpr char kPrometheusTextContentType[] = "text/plain; version=0.0.4; charset=utf-8";

class PrometheusText {
 public:
  enum class Type { kCounter, kGauge, kHistogram };

  // Starts a family: its HELP and TYPE lines. Call once per family, before its samples.
  void Family(absl::string_view name, Type type, absl::string_view help);

  void Sample(absl::string_view name, std::initializer_list<Label> labels, double value);
  void Sample(absl::string_view name, std::initializer_list<Label> labels, std::uint64_t value);
  // The same with one more label after `labels` (a histogram's "le", a code).
  void Sample(absl::string_view name, std::initializer_list<Label> labels, Label extra,
              std::uint64_t value);

  const std::string& text() const { return text_; }

 private:
  void Name(absl::string_view name, std::initializer_list<Label> labels, const Label* extra);

  std::string text_;
};

// "0.005", "1", "+Inf": a histogram bound as the "le" label spells it.
std::string FormatBound(double bound);

}  // namespace motionq::server::metrics

#endif  // MOTIONQ_SERVER_METRICS_PROMETHEUS_TEXT_H_
