#include "core/dtw.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/internal/semantic_cube.h"

namespace motionq {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Reused by every call on a thread, so that a search's many DTWs allocate nothing.
struct DtwScratch {
  BandWindows windows;
  // Row buffers hold column j at index j + 1; index 0 is column -1, always +infinity.
  std::vector<double> previous, current;
  std::vector<double> local;  // the local costs of the row being filled
};

// `row_costs(i, first, last, out)` writes the local costs of cells (i, first..last) to out.
template <typename RowCosts>
double Dtw(int n, int m, const DtwOptions& options, const RowCosts& row_costs) {
  if (n == 0 || m == 0) return kInfinity;
  thread_local DtwScratch scratch;
  if (options.windows == nullptr) DtwBand(n, m, options.band_fraction, scratch.windows);
  const BandWindows& windows = options.windows ? *options.windows : scratch.windows;
  const int* lo = windows.lo.data();
  const int* hi = windows.hi.data();
  const double abandon = options.abandon_above * (n + m);
  std::vector<double>& previous = scratch.previous;
  std::vector<double>& current = scratch.current;
  previous.assign(m + 1, kInfinity);
  current.assign(m + 1, kInfinity);
  scratch.local.resize(m);
  double* local = scratch.local.data();

  // Row 0 (lo[0] == 0): the only path runs along it.
  row_costs(0, 0, hi[0], local);
  double sum = 0;
  for (int j = 0; j <= hi[0]; ++j) previous[j + 1] = sum += local[j];
  if (previous[1] > abandon) return kInfinity;
  // The columns `current` holds finite values in (row i - 2), cleared before it is refilled.
  int stale_lo = 0, stale_hi = -1, previous_lo = 0, previous_hi = hi[0];
  for (int i = 1; i < n; ++i) {
    std::fill(current.begin() + stale_lo + 1, current.begin() + stale_hi + 2, kInfinity);
    const int first = lo[i], last = hi[i];
    // Costs first: they do not depend on each other, so they vectorise; the recurrence below is
    // a chain through `left`.
    row_costs(i, first, last, local);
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
  if (previous[m] > abandon) return kInfinity;
  return previous[m] / (n + m);
}

// std::lround for x >= 0 (half away from zero), without its library call: x - floor(x) is
// exact there.
int RoundHalfUp(double x) {
  const double below = std::floor(x);
  return static_cast<int>(x - below >= 0.5 ? below + 1 : below);
}

}  // namespace

void DtwBand(int n, int m, double band_fraction, BandWindows& windows) {
  std::vector<int>& lo = windows.lo;
  std::vector<int>& hi = windows.hi;
  lo.assign(n, 0);
  hi.assign(n, m - 1);
  if (band_fraction >= 1.0) return;
  auto position = [n](int i) { return n == 1 ? 0.0 : static_cast<double>(i) / (n - 1); };
  for (int i = 0; i < n; ++i) {
    const double t = position(i);
    const int diagonal = RoundHalfUp(t * (m - 1));
    lo[i] = std::clamp(static_cast<int>(std::ceil((t - band_fraction) * (m - 1))), 0, diagonal);
    hi[i] =
        std::clamp(static_cast<int>(std::floor((t + band_fraction) * (m - 1))), diagonal, m - 1);
  }
  // A path moves at most one column per row: each row reaches up to where the next one starts.
  for (int i = 0; i + 1 < n; ++i) hi[i] = std::max(hi[i], lo[i + 1] - 1);
  hi[n - 1] = m - 1;
}

double DtwDistance(const FeatureMatrix& a, const FeatureMatrix& b, const DtwOptions& options) {
  return Dtw(static_cast<int>(a.rows()), static_cast<int>(b.rows()), options,
             [&](int i, int first, int last, double* out) {
               const double a0 = a(i, 0), a1 = a(i, 1), a2 = a(i, 2);
               for (int j = first; j <= last; ++j) {
                 const double d0 = a0 - b(j, 0), d1 = a1 - b(j, 1), d2 = a2 - b(j, 2);
                 out[j - first] = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
               }
             });
}

// Costs in single precision, as the features are stored: 4 to 16 per vector operation.
double DtwDistance(std::span<const FeaturePoint> a, std::span<const FeaturePoint> b,
                   const DtwOptions& options) {
  return Dtw(static_cast<int>(a.size()), static_cast<int>(b.size()), options,
             [&](int i, int first, int last, double* out) {
               const float a0 = a[i][0], a1 = a[i][1], a2 = a[i][2];
               const FeaturePoint* row = b.data();
               for (int j = first; j <= last; ++j) {
                 const float d0 = a0 - row[j][0], d1 = a1 - row[j][1], d2 = a2 - row[j][2];
                 out[j - first] = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
               }
             });
}

double DtwDistance(std::span<const Symbol> a, std::span<const Symbol> b,
                   const DtwOptions& options) {
  return Dtw(static_cast<int>(a.size()), static_cast<int>(b.size()), options,
             [&](int i, int first, int last, double* out) {
               for (int j = first; j <= last; ++j) {
                 out[j - first] = internal::SymbolPartDistance(a[i], b[j]);
               }
             });
}

}  // namespace motionq
