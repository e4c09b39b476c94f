#include "search/indexed_clip.h"

#include <algorithm>
#include <utility>

#include "core/quantization.h"

namespace motionq::search {

std::vector<FeaturePoint> ToFeaturePoints(const FeatureMatrix& features) {
  std::vector<FeaturePoint> points(features.rows());
  for (Eigen::Index i = 0; i < features.rows(); ++i) {
    for (int d = 0; d < 3; ++d) points[i][d] = static_cast<float>(features(i, d));
  }
  return points;
}

bool IndexFilter::Matches(const IndexedClipInfo& clip) const {
  if (label && clip.label != *label) return false;
  if (subject && clip.subject != *subject) return false;
  for (const auto& wanted : tags) {
    if (std::find(clip.tags.begin(), clip.tags.end(), wanted) == clip.tags.end()) return false;
  }
  return true;
}

IndexedClipInfo IndexUnderCodebook(const Codebook& codebook, const FeatureMatrix& raw_features) {
  QuantizedClip quantized = QuantizeFeatures(codebook, raw_features);
  IndexedClipInfo clip;
  clip.histogram = quantized.histogram;
  clip.features = ToFeaturePoints(codebook.Normalise(raw_features));
  clip.symbols = std::move(quantized.symbols);
  return clip;
}

}  // namespace motionq::search
