// What the search index keeps of one clip: the fields searches filter on and hits report, its
// histogram, and the sequences DTW compares.
#ifndef MOTIONQ_SEARCH_INDEXED_CLIP_H_
#define MOTIONQ_SEARCH_INDEXED_CLIP_H_

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/clip_labels.h"
#include "core/codebook.h"
#include "core/dtw.h"
#include "core/symbol.h"

namespace motionq::search {

// Its labels, then what searches compare. Immutable once indexed (shared with searches that
// hold it).
struct IndexedClipInfo : ClipLabels {
  std::int64_t clip_id = 0;
  Histogram histogram{};
  // One row per window, normalised under the index's codebook, in single precision. Empty
  // when not known: the clip then takes no part in DTW rankings.
  std::vector<FeaturePoint> features;
  // One symbol per window under the index's codebook; empty when not known.
  std::vector<Symbol> symbols;
  // Frame rate and frames, where segment matches are placed in time; 0 when not known.
  double fps = 0;
  std::int64_t frame_count = 0;
};

// Converts normalised double-precision features to the index's form.
std::vector<FeaturePoint> ToFeaturePoints(const FeatureMatrix& features);

// A clip's histogram, normalised features and symbols under `codebook`, from its raw window
// features; the id, name and the rest are the caller's to fill.
IndexedClipInfo IndexUnderCodebook(const Codebook& codebook, const FeatureMatrix& raw_features);

// Exact-match restriction of a search; an unset field matches everything.
struct IndexFilter {
  std::optional<std::string> label;
  std::optional<std::string> subject;
  Tags tags;  // every key=value must be present on the clip

  bool empty() const { return !label && !subject && tags.empty(); }
  bool Matches(const IndexedClipInfo& clip) const;
};

}  // namespace motionq::search

#endif  // MOTIONQ_SEARCH_INDEXED_CLIP_H_
