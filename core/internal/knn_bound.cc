#include "core/internal/knn_bound.h"

#include <algorithm>
#include <cmath>

namespace motionq::internal {
namespace {

constexpr double kCodeScale = 255;
// The kernels' float distances are within a few units in the last place (2^-24, 6e-8) of the
// real ones the bound is derived for; these margins are far wider.
constexpr double kRelativeMargin = 1e-4;

// The smallest sum of `bins` capped terms that implies an L1 distance of at least `l1` over them.
std::uint8_t LimitFor(double l1, int bins) {
  const double limit = std::ceil(bins + kCodeScale * l1);
  if (!(limit < PruneLimit::kNoLimit)) return PruneLimit::kNoLimit;
  return static_cast<std::uint8_t>(std::max(limit, 0.0));
}

}  // namespace

std::uint8_t BinCode(float bin) {
  if (!(bin >= 0 && bin < 1)) return 255;  // also NaN
  return static_cast<std::uint8_t>(std::floor(static_cast<double>(bin) * kCodeScale));
}

PruneLimit::PruneLimit(HistogramMetric metric, const float (&query)[kSymbolCount],
                       double largest_row_sum)
    : metric_(metric), sums_(largest_row_sum) {
  for (int b = 0; b < kSymbolCount; ++b) {
    if (!(query[b] >= 0 && std::isfinite(query[b]))) enabled_ = false;
    query_codes_[b] = BinCode(query[b]);
    sums_ += query[b];
    if (metric == HistogramMetric::kChiSquare && query[b] == 0) ++zero_bin_count_;
  }
  if (!std::isfinite(sums_)) enabled_ = false;
}

PruneLimit::Limits PruneLimit::For(float threshold) const {
  if (!enabled_ || !std::isfinite(threshold)) return {kNoLimit, kNoLimit};
  const double beaten = static_cast<double>(threshold) * (1 + kRelativeMargin);
  double l1 = 0;  // an L1 distance of at least this implies a distance of at least `beaten`
  switch (metric_) {
    case HistogramMetric::kL1:
      l1 = beaten;
      break;
    case HistogramMetric::kL2:
      l1 = std::sqrt(8 * std::max(beaten, 0.0));
      break;
    case HistogramMetric::kChiSquare:
      l1 = std::sqrt(std::max(beaten, 0.0) * sums_);
      break;
    case HistogramMetric::kIntersection:
      // Its float rounding is absolute, in units of the sums (the kernel's 1 - sum of minima).
      l1 = 2 * (beaten - 1) + sums_ + 2 * kRelativeMargin * (1 + sums_);
      break;
  }
  return {LimitFor(l1, kSymbolCount),
          zero_bin_count_ > 0 ? LimitFor(beaten, zero_bin_count_) : kNoLimit};
}

}  // namespace motionq::internal
