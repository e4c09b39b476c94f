// A lower bound of every histogram metric from 8-bit codes of the bins, with which the k-NN
// scan skips the rows that cannot enter its result before computing their distances: the codes
// take a quarter of the floats' memory and need no division.
//
// A bin x >= 0 is coded c = min(floor(255 x), 255), so x lies in [c, c + 1) / 255 (at least 1
// for c = 255). With the query coded qc alike, |x - q| >= (max(|c - qc|, 1) - 1) / 255 in every
// bin, hence L1 >= (B - 8) / 255 for B = the sum over the 8 bins of min(max(|c - qc|, 1), 31)
// (the cap keeps B within a byte, at most 248, and only loosens the bound), and
//   L2^2 >= L1^2 / 8,  chi-square >= L1^2 / (sum x + sum q)  (both Cauchy-Schwarz),
//   intersection = 1 - (sum x + sum q - L1) / 2.
// Chi-square has a second, often tighter bound: where the query's bin is 0 its term is x itself,
// so chi-square >= (Z - z) / 255 for Z = the sum of the same capped terms over those z bins.
// The scan computes B (and Z) for many rows at once and compares them with PruneLimit::For().
//
// Value types; thread-compatible.
#ifndef MOTIONQ_CORE_INTERNAL_KNN_BOUND_H_
#define MOTIONQ_CORE_INTERNAL_KNN_BOUND_H_

#include <cstdint>

#include "core/histogram_distance.h"
#include "core/symbol.h"

namespace motionq::internal {

// The code of a finite bin >= 0 (for anything else, 255).
std::uint8_t BinCode(float bin);

class PruneLimit {
 public:
  // `query` is the query as the kernels read it (one float per bin); `largest_row_sum` is at
  // least the bin sum of every row scanned. A query with a negative or non-finite bin prunes
  // nothing.
  PruneLimit(HistogramMetric metric, const float (&query)[kSymbolCount], double largest_row_sum);

  static constexpr int kBinCap = 31;
  static constexpr std::uint8_t kNoLimit = 255;  // above every B

  // The query's bin codes, as BinCode gives them.
  const std::uint8_t (&query_codes() const)[kSymbolCount] { return query_codes_; }

  // A row whose B is at least `all`, or whose Z is at least `zero_bins`, has a distance of at
  // least `threshold` (the scan's k-th best distance so far; squared for L2) also as the kernels
  // compute it in floats, so it cannot enter. Each between 0 (prune every row) and kNoLimit.
  struct Limits {
    std::uint8_t all;
    std::uint8_t zero_bins;
  };
  Limits For(float threshold) const;

 private:
  HistogramMetric metric_;
  bool enabled_ = true;
  double sums_ = 0;  // largest_row_sum + the query's bin sum
  int zero_bin_count_ = 0;
  std::uint8_t query_codes_[kSymbolCount] = {};
};

}  // namespace motionq::internal

#endif  // MOTIONQ_CORE_INTERNAL_KNN_BOUND_H_
