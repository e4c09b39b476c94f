#include "search/subsequence_search.h"

#include "absl/strings/str_cat.h"
#include "search/internal/subsequence_dtw.h"

namespace motionq::search {

absl::Status ValidateSegmentSearch(const SearchQuery& query, const SegmentSearchOptions& options) {
  if (options.k < 1 || options.k > kMaxK) {
    return absl::InvalidArgumentError(
        absl::StrCat("k must be between 1 and ", kMaxK, ", not ", options.k));
  }
  if (options.matches_per_clip < 1 || options.matches_per_clip > kMaxK) {
    return absl::InvalidArgumentError(absl::StrCat("matches per clip must be between 1 and ", kMaxK,
                                                   ", not ", options.matches_per_clip));
  }
  if (!(options.min_length_ratio > 0 && options.min_length_ratio <= 1)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the shortest match, as a fraction of the query's length, must be in (0, 1], not ",
        options.min_length_ratio));
  }
  if (!(options.max_length_ratio >= 1 && options.max_length_ratio <= kMaxLengthRatioLimit)) {
    return absl::InvalidArgumentError(
        absl::StrCat("the longest match, as a multiple of the query's length, must be in [1, ",
                     kMaxLengthRatioLimit, "], not ", options.max_length_ratio));
  }
  if (!(options.band_fraction >= 0 && options.band_fraction <= 1)) {
    return absl::InvalidArgumentError(
        absl::StrCat("the DTW band must be between 0 and 1, not ", options.band_fraction));
  }
  if (!(options.max_distance >= 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("the distance threshold must be at least 0, not ", options.max_distance));
  }
  if (options.sequence == SegmentSequence::kFeatures && query.features.empty()) {
    return absl::InvalidArgumentError("the query has no window features to compare by DTW");
  }
  if (options.sequence == SegmentSequence::kSymbols && query.symbols.empty()) {
    return absl::InvalidArgumentError("the query has no symbols to compare by DTW");
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<SegmentMatch>> FindSegments(
    const SearchQuery& query, std::span<const std::shared_ptr<const IndexedClipInfo>> clips,
    const SegmentSearchOptions& options, SegmentSearchStats* stats) {
  if (absl::Status status = ValidateSegmentSearch(query, options); !status.ok()) return status;
  std::vector<SegmentMatch> matches =
      internal::SearchSegments(query, clips, options, internal::Pruning::kBounds, stats);
  if (options.cut_at_distance_jump) CutAtDistanceJump(matches);
  return matches;
}

void CutAtDistanceJump(std::vector<SegmentMatch>& matches) {
  for (std::size_t i = 1; i < matches.size(); ++i) {
    const double before = matches[i - 1].distance;
    if (before > 0 && matches[i].distance > kRepetitionJump * before) {
      matches.resize(i);
      return;
    }
  }
}

}  // namespace motionq::search
