// Bounding boxes of any range of a feature sequence in O(1), after an O(n log n) build: a sparse
// table of minima and maxima, coordinate-major so that each level is built by vector
// operations. Used for the query's envelopes in the segment summaries' bounds.
//
// Not thread-safe; Of may be called concurrently once built.
#ifndef MOTIONQ_SEARCH_INTERNAL_RANGE_BOXES_H_
#define MOTIONQ_SEARCH_INTERNAL_RANGE_BOXES_H_

#include <algorithm>
#include <array>
#include <bit>
#include <span>
#include <vector>

#include "core/dtw.h"

namespace motionq::search::internal {

struct Box {
  std::array<float, 3> lo, hi;
};

class RangeBoxes {
 public:
  explicit RangeBoxes(std::span<const FeaturePoint> points);

  // The box of points[first..last], first <= last.
  Box Of(int first, int last) const;

 private:
  const float* Row(const std::vector<float>& table, int level, int d) const {
    return table.data() + (static_cast<std::size_t>(level) * 3 + d) * n_;
  }

  int n_ = 0;
  std::vector<float> lo_, hi_;  // [level][coordinate][i]: level k covers 2^k points from i
};

}  // namespace motionq::search::internal

#endif  // MOTIONQ_SEARCH_INTERNAL_RANGE_BOXES_H_
