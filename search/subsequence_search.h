// Segment search: where, inside every stored clip, a query motion happens. Subsequence DTW,
// open at both ends: for a query of n windows, every sub-range [first, last] of a clip's windows
// is a candidate match, at the DTW distance between the query and that sub-range.
//
// Distance: the cost of the cheapest monotone alignment of the query with the sub-range of L
// windows, divided by (n + L), as core/dtw.h normalises whole clips. With band_fraction >= 1 a
// match's distance is exactly DtwDistance(query, sub-range).
//
// Length: L lies in [ceil(min_length_ratio n), floor(max_length_ratio n)] (at least 1).
//
// Band, relative to the query length: core/dtw.h's band lets query window i meet the windows
// of a sequence of L windows whose normalised time is within band_fraction of i's. Here L is
// not known while a match is followed from its start, so the band is the union of that over
// every allowed length: query window i may be aligned with match offsets j (clip window
// first + j) in [min_length_ratio (i - b n), max_length_ratio (i + b n)] with b =
// band_fraction, rounded inwards (ceil of the lower edge, floor of the upper) and clamped to
// [0, max length - 1]. Offset 0 is always allowed for window 0 and a path always exists; a
// length whose last offset lies outside the last window's range is not a match. band_fraction
// >= 1 allows every offset.
//
// Several matches per clip: a clip's matches are chosen greedily, the lowest (distance, first,
// last) of all sub-ranges first, then the lowest of those overlapping none chosen so far, and so
// on, up to `matches_per_clip` and up to `max_distance`. The result is the k lowest of every
// clip's matches, ordered by (distance, clip id, first window). It is exact: the same as
// computing every sub-range's distance and selecting as above (tests/search prove it).
//
// Repetitions: with cut_at_distance_jump, the result ends before its first jump in distance,
// the first match more than kRepetitionJump times as far as the one before it (a match at
// distance 0, such as the query's own place, is no reference). The matches of one repeated
// motion lie close together and the rest of the clip well above them, so searching one clip
// this way counts the repetitions without a threshold chosen beforehand.
//
// Work: clips are visited from the lowest nearest-point bound up (every query window costs at
// least its distance to the nearest point of the clip, here of a box of 32 windows); a clip
// whose bound exceeds the current k-th distance is skipped. In a clip, a reverse open-end DTW
// pass (SPRING's, Sakurai et al. 2007, run backwards) bounds every start from below, so that
// only starts that can still enter the k best are followed, each with early abandoning.
//
// Pure functions; thread-safe. INVALID_ARGUMENT for options out of range or a query without
// the sequence it compares.
#ifndef MOTIONQ_SEARCH_SUBSEQUENCE_SEARCH_H_
#define MOTIONQ_SEARCH_SUBSEQUENCE_SEARCH_H_

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "absl/status/statusor.h"
#include "search/indexed_clip.h"
#include "search/query.h"

namespace motionq::search {

enum class SegmentSequence : std::uint8_t { kFeatures, kSymbols };

inline constexpr double kDefaultMinLengthRatio = 0.5;
inline constexpr double kDefaultMaxLengthRatio = 2.0;
inline constexpr double kMaxLengthRatioLimit = 10.0;
inline constexpr int kDefaultMatchesPerClip = 10;
inline constexpr double kRepetitionJump = 1.5;

struct SegmentSearchOptions {
  int k = 10;                                     // 1..kMaxK
  int matches_per_clip = kDefaultMatchesPerClip;  // 1..kMaxK
  SegmentSequence sequence = SegmentSequence::kFeatures;
  double min_length_ratio = kDefaultMinLengthRatio;               // (0, 1]
  double max_length_ratio = kDefaultMaxLengthRatio;               // [1, kMaxLengthRatioLimit]
  double band_fraction = kDefaultBand;                            // [0, 1]
  double max_distance = std::numeric_limits<double>::infinity();  // matches above are dropped
  bool cut_at_distance_jump = false;  // end the result before its first jump (above)
  IndexFilter filter;
  // When set, only this clip is searched (counting a motion's repetitions in it).
  std::optional<std::int64_t> clip_id;
};

struct SegmentMatch {
  std::shared_ptr<const IndexedClipInfo> clip;  // never null
  int first_window = 0;
  int last_window = 0;  // inclusive
  double distance = 0;
};

// Where the work went. A start is a clip window a match may begin at.
struct SegmentSearchStats {
  std::int64_t clips = 0;             // clips with the compared sequence
  std::int64_t clips_pruned = 0;      // skipped on their nearest-point bound
  std::int64_t starts = 0;            // starts of the clips not skipped
  std::int64_t starts_pruned = 0;     // skipped on the reverse pass's bound
  std::int64_t cells = 0;             // DTW cells computed from followed starts
  std::int64_t exhaustive_cells = 0;  // cells following every start of every clip would take
};

// Validates the options against the query.
absl::Status ValidateSegmentSearch(const SearchQuery& query, const SegmentSearchOptions& options);

// Searches `clips` (the filter is applied here). The query's spans must outlive the call.
// Drops the matches from the first jump in distance on (above); `matches` in result order.
void CutAtDistanceJump(std::vector<SegmentMatch>& matches);

absl::StatusOr<std::vector<SegmentMatch>> FindSegments(
    const SearchQuery& query, std::span<const std::shared_ptr<const IndexedClipInfo>> clips,
    const SegmentSearchOptions& options, SegmentSearchStats* stats = nullptr);

}  // namespace motionq::search

#endif  // MOTIONQ_SEARCH_SUBSEQUENCE_SEARCH_H_
