#include "core/dtw.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/internal/semantic_cube.h"

namespace motionq {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Allowed column range [lo[i], hi[i]] of each row: the Sakoe-Chiba band around the (scaled)
// diagonal, widened where needed so that a monotone path from (0, 0) to (n-1, m-1) exists.
void BandLimits(int n, int m, double fraction, std::vector<int>& lo, std::vector<int>& hi) {
  lo.assign(n, 0);
  hi.assign(n, m - 1);
  if (fraction >= 1.0) return;
  auto position = [n](int i) { return n == 1 ? 0.0 : static_cast<double>(i) / (n - 1); };
  for (int i = 0; i < n; ++i) {
    const double t = position(i);
    const int diagonal = static_cast<int>(std::lround(t * (m - 1)));
    lo[i] = std::clamp(static_cast<int>(std::ceil((t - fraction) * (m - 1))), 0, diagonal);
    hi[i] = std::clamp(static_cast<int>(std::floor((t + fraction) * (m - 1))), diagonal, m - 1);
  }
  for (int i = 0; i + 1 < n; ++i) hi[i] = std::max(hi[i], lo[i + 1] - 1);
  hi[n - 1] = m - 1;
}

template <typename Cost>
double Dtw(int n, int m, const DtwOptions& options, const Cost& cost) {
  if (n == 0 || m == 0) return kInfinity;
  std::vector<int> lo, hi;
  BandLimits(n, m, options.band_fraction, lo, hi);
  const double abandon = options.abandon_above * (n + m);
  std::vector<double> previous(m, kInfinity), current(m, kInfinity);
  // The column range each buffer holds finite values in (row i-1 and row i-2).
  int previous_lo = 0, previous_hi = -1, current_lo = 0, current_hi = -1;
  for (int i = 0; i < n; ++i) {
    if (current_hi >= current_lo) {
      std::fill(current.begin() + current_lo, current.begin() + current_hi + 1, kInfinity);
    }
    double row_min = kInfinity;
    for (int j = lo[i]; j <= hi[i]; ++j) {
      double best;
      if (i == 0 && j == 0) {
        best = 0;
      } else {
        best = previous[j];
        if (j > 0) best = std::min({best, current[j - 1], previous[j - 1]});
      }
      current[j] = best + cost(i, j);
      row_min = std::min(row_min, current[j]);
    }
    if (row_min > abandon) return kInfinity;
    std::swap(previous, current);
    current_lo = previous_lo;
    current_hi = previous_hi;
    previous_lo = lo[i];
    previous_hi = hi[i];
  }
  return previous[m - 1] / (n + m);
}

}  // namespace

double DtwDistance(const FeatureMatrix& a, const FeatureMatrix& b, const DtwOptions& options) {
  return Dtw(static_cast<int>(a.rows()), static_cast<int>(b.rows()), options, [&](int i, int j) {
    const double d0 = a(i, 0) - b(j, 0), d1 = a(i, 1) - b(j, 1), d2 = a(i, 2) - b(j, 2);
    return std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
  });
}

double DtwDistance(std::span<const Symbol> a, std::span<const Symbol> b,
                   const DtwOptions& options) {
  return Dtw(static_cast<int>(a.size()), static_cast<int>(b.size()), options,
             [&](int i, int j) { return double(internal::SymbolPartDistance(a[i], b[j])); });
}

}  // namespace motionq
