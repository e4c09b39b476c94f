#include "search/internal/range_boxes.h"

namespace motionq::search::internal {

RangeBoxes::RangeBoxes(std::span<const FeaturePoint> points) : n_(static_cast<int>(points.size())) {
  const int levels = std::bit_width(static_cast<unsigned>(std::max(n_, 1)));
  lo_.resize(static_cast<std::size_t>(levels) * 3 * n_);
  hi_.resize(lo_.size());
  const auto row = [this](std::vector<float>& table, int level, int d) {
    return table.data() + (static_cast<std::size_t>(level) * 3 + d) * n_;
  };
  for (int d = 0; d < 3; ++d) {
    float* lo = row(lo_, 0, d);
    float* hi = row(hi_, 0, d);
    for (int i = 0; i < n_; ++i) lo[i] = hi[i] = points[i][d];
  }
  for (int k = 1; k < levels; ++k) {
    const int half = 1 << (k - 1), count = n_ - (1 << k) + 1;
    for (int d = 0; d < 3; ++d) {
      const float* lo_in = row(lo_, k - 1, d);
      const float* hi_in = row(hi_, k - 1, d);
      float* lo = row(lo_, k, d);
      float* hi = row(hi_, k, d);
      for (int i = 0; i < count; ++i) {
        lo[i] = std::min(lo_in[i], lo_in[i + half]);
        hi[i] = std::max(hi_in[i], hi_in[i + half]);
      }
    }
  }
}

Box RangeBoxes::Of(int first, int last) const {
  const int k = std::bit_width(static_cast<unsigned>(last - first + 1)) - 1;
  const int second = last - (1 << k) + 1;
  Box box;
  for (int d = 0; d < 3; ++d) {
    const float* lo = Row(lo_, k, d);
    const float* hi = Row(hi_, k, d);
    box.lo[d] = std::min(lo[first], lo[second]);
    box.hi[d] = std::max(hi[first], hi[second]);
  }
  return box;
}

}  // namespace motionq::search::internal
