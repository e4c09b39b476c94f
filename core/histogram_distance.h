// Distances between 8-bin symbol histograms.
//
//   L1:           sum |a - b|
//   L2:           sqrt(sum (a - b)^2)
//   chi-square:   sum (a - b)^2 / (a + b), bins with a + b == 0 contribute 0
//   intersection: 1 - sum min(a, b)   (0 for identical normalised histograms)
//
// All are symmetric and 0 for identical histograms. Pure functions, thread-safe.
#ifndef MOTIONQ_CORE_HISTOGRAM_DISTANCE_H_
#define MOTIONQ_CORE_HISTOGRAM_DISTANCE_H_

#include <cstdint>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/symbol.h"

namespace motionq {

enum class HistogramMetric : std::uint8_t { kL1, kL2, kChiSquare, kIntersection };

// The names of util/option_names.h: "l1", "l2", "chi-square" (old name "chi2"), "intersection".
std::string_view HistogramMetricName(HistogramMetric metric);
absl::StatusOr<HistogramMetric> ParseHistogramMetric(std::string_view name);

double HistogramDistance(const Histogram& a, const Histogram& b, HistogramMetric metric);

}  // namespace motionq

#endif  // MOTIONQ_CORE_HISTOGRAM_DISTANCE_H_
