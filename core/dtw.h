// Dynamic time warping between per-window sequences: feature rows (Euclidean local cost) or
// symbol sequences (local cost = number of body parts, of torso/arms/legs, in which the two
// symbols differ, so TA vs T costs 1 and null vs TAL costs 3).
//
// The result is the cost of the cheapest monotone alignment divided by (n + m), so clips of
// different lengths compare fairly. Optional Sakoe-Chiba band on normalised time: cell (i, j)
// is allowed when |i/(n-1) - j/(m-1)| <= band_fraction, widened where needed so that a path
// exists (DtwBand gives the exact cells; band_fraction >= 1 means no band). Optional
// early abandoning: a distance above `abandon_above` is returned as +infinity, as soon as no
// path can stay at or below it; a finite result is exact. An empty sequence gives +infinity.
// Pure functions, thread-safe.
#ifndef MOTIONQ_CORE_DTW_H_
#define MOTIONQ_CORE_DTW_H_

#include <array>
#include <limits>
#include <span>
#include <vector>

#include "core/symbol.h"

namespace motionq {

// One window's features in single precision: the form the search index keeps them in.
using FeaturePoint = std::array<float, 3>;

// The allowed columns [lo[i], hi[i]] of each row i of an n x m DTW under a band (DtwBand); both
// are non-decreasing in i, lo[0] = 0 and hi[n-1] = m-1.
struct BandWindows {
  std::vector<int> lo, hi;
};
// n and m must be positive.
void DtwBand(int n, int m, double band_fraction, BandWindows& windows);

struct DtwOptions {
  double band_fraction = 1.0;
  // Optional: DtwBand(n, m, band_fraction) computed once by a caller that runs many DTWs of
  // the same shape (it must match; nothing checks it).
  const BandWindows* windows = nullptr;
  double abandon_above = std::numeric_limits<double>::infinity();
};

double DtwDistance(const FeatureMatrix& a, const FeatureMatrix& b, const DtwOptions& options = {});
double DtwDistance(std::span<const FeaturePoint> a, std::span<const FeaturePoint> b,
                   const DtwOptions& options = {});
double DtwDistance(std::span<const Symbol> a, std::span<const Symbol> b,
                   const DtwOptions& options = {});

}  // namespace motionq

#endif  // MOTIONQ_CORE_DTW_H_
