#include "core/histogram_distance.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "util/option_names.h"

namespace motionq {

static_assert(kMetricNames[static_cast<int>(HistogramMetric::kL1)].name == "l1" &&
              kMetricNames[static_cast<int>(HistogramMetric::kL2)].name == "l2" &&
              kMetricNames[static_cast<int>(HistogramMetric::kChiSquare)].name == "chi-square" &&
              kMetricNames[static_cast<int>(HistogramMetric::kIntersection)].name ==
                  "intersection");

std::string_view HistogramMetricName(HistogramMetric metric) {
  const auto index = static_cast<std::size_t>(metric);
  return index < kMetricNames.size() ? kMetricNames[index].name : "unknown";
}

absl::StatusOr<HistogramMetric> ParseHistogramMetric(std::string_view name) {
  if (auto metric = FindOption<HistogramMetric>(kMetricNames, name)) return *metric;
  return absl::InvalidArgumentError(absl::StrCat("unknown histogram metric '", std::string(name),
                                                 "' (expected ", OptionNameList(kMetricNames),
                                                 ")"));
}

double HistogramDistance(const Histogram& a, const Histogram& b, HistogramMetric metric) {
  double total = 0;
  for (int i = 0; i < kSymbolCount; ++i) {
    const double diff = a[i] - b[i];
    switch (metric) {
      case HistogramMetric::kL1:
        total += std::abs(diff);
        break;
      case HistogramMetric::kL2:
        total += diff * diff;
        break;
      case HistogramMetric::kChiSquare:
        if (a[i] + b[i] > 0) total += diff * diff / (a[i] + b[i]);
        break;
      case HistogramMetric::kIntersection:
        total += std::min(a[i], b[i]);
        break;
    }
  }
  if (metric == HistogramMetric::kL2) return std::sqrt(total);
  if (metric == HistogramMetric::kIntersection) return 1.0 - total;
  return total;
}

}  // namespace motionq
