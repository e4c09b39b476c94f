#include "core/histogram_distance.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace motionq {

std::string_view HistogramMetricName(HistogramMetric metric) {
  switch (metric) {
    case HistogramMetric::kL1:
      return "l1";
    case HistogramMetric::kL2:
      return "l2";
    case HistogramMetric::kChiSquare:
      return "chi-square";
    case HistogramMetric::kIntersection:
      return "intersection";
  }
  return "unknown";
}

absl::StatusOr<HistogramMetric> ParseHistogramMetric(std::string_view name) {
  for (HistogramMetric metric : {HistogramMetric::kL1, HistogramMetric::kL2,
                                 HistogramMetric::kChiSquare, HistogramMetric::kIntersection}) {
    if (name == HistogramMetricName(metric)) return metric;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown histogram metric '", std::string(name),
                   "' (expected l1, l2, chi-square or intersection)"));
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
