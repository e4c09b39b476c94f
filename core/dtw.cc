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

// Reused by every call on a thread, so that re-ranking a few dozen candidates allocates nothing.
struct DtwScratch {
  std::vector<int> lo, hi;
  // Row buffers hold column j at index j + 1; index 0 is column -1, always +infinity.
  std::vector<double> previous, current;
  std::vector<double> local;  // the local costs of the row being filled
};

template <typename Cost>
double Dtw(int n, int m, const DtwOptions& options, const Cost& cost) {
  if (n == 0 || m == 0) return kInfinity;
  thread_local DtwScratch scratch;
  std::vector<int>& lo = scratch.lo;
  std::vector<int>& hi = scratch.hi;
  BandLimits(n, m, options.band_fraction, lo, hi);
  const double abandon = options.abandon_above * (n + m);
  std::vector<double>& previous = scratch.previous;
  std::vector<double>& current = scratch.current;
  previous.assign(m + 1, kInfinity);
  current.assign(m + 1, kInfinity);
  scratch.local.resize(m);
  double* local = scratch.local.data();

  // Row 0 (lo[0] == 0): the only path runs along it.
  double sum = 0;
  for (int j = 0; j <= hi[0]; ++j) previous[j + 1] = sum += cost(0, j);
  if (previous[1] > abandon) return kInfinity;
  // The columns `current` holds finite values in (row i - 2), cleared before it is refilled.
  int stale_lo = 0, stale_hi = -1, previous_lo = 0, previous_hi = hi[0];
  for (int i = 1; i < n; ++i) {
    std::fill(current.begin() + stale_lo + 1, current.begin() + stale_hi + 2, kInfinity);
    const int first = lo[i], last = hi[i];
    // Costs first: they do not depend on each other, so they overlap; the recurrence below is a
    // chain through `left`.
    for (int j = first; j <= last; ++j) local[j - first] = cost(i, j);
    double left = kInfinity;  // the cell to the left, outside the band at j == first
    double row_min = kInfinity;
    for (int j = first; j <= last; ++j) {
      left = std::min({previous[j + 1], previous[j], left}) + local[j - first];
      current[j + 1] = left;
      row_min = std::min(row_min, left);
    }
    if (row_min > abandon) return kInfinity;
    std::swap(previous, current);
    stale_lo = previous_lo;
    stale_hi = previous_hi;
    previous_lo = first;
    previous_hi = last;
  }
  return previous[m] / (n + m);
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
