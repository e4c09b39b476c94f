// Dynamic time warping between per-window sequences: feature rows (Euclidean local cost) or
// symbol sequences (local cost = number of body parts, of torso/arms/legs, in which the two
// symbols differ, so TA vs T costs 1 and null vs TAL costs 3).
//
// The result is the cost of the cheapest monotone alignment divided by (n + m), so clips of
// different lengths compare fairly. Optional Sakoe-Chiba band: cell (i, j) is allowed only when
// |i/n - j/m| <= band_fraction (band_fraction >= 1 means no band). Optional early abandoning:
// once every cell of a row exceeds `abandon_above` (in normalised units), +infinity is
// returned. An empty sequence gives +infinity. Pure functions, thread-safe.
#ifndef MOTIONQ_CORE_DTW_H_
#define MOTIONQ_CORE_DTW_H_

#include <limits>
#include <span>

#include "core/symbol.h"

namespace motionq {

struct DtwOptions {
  double band_fraction = 1.0;
  double abandon_above = std::numeric_limits<double>::infinity();
};

double DtwDistance(const FeatureMatrix& a, const FeatureMatrix& b, const DtwOptions& options = {});
double DtwDistance(std::span<const Symbol> a, std::span<const Symbol> b,
                   const DtwOptions& options = {});

}  // namespace motionq

#endif  // MOTIONQ_CORE_DTW_H_
