// The server's in-memory search index: every stored clip's histogram under the active
// codebook, with the clip fields that searches filter on and that hits report.
//
// Histograms live in core/knn's HistogramIndex (contiguous bin-major float blocks), so a search
// over 100,000 clips is one vectorised pass; a filter is checked only for clips close enough to
// enter the result.
//
// Thread safety: all methods may be called concurrently. Searches take a shared lock;
// Upsert/Remove/Reset take an exclusive one, so a search sees the index either before or after
// a change, never half of it. Writers are not starved by a steady stream of searches (glibc's
// rwlock prefers readers): a writer first takes `writer_gate_`, which new readers pass through. The
// index does not talk to storage: the caller updates it after its database write commits, and
// serialises those updates with the writes themselves, so the index order of changes matches the
// database's.
#ifndef MOTIONQ_SEARCH_CLIP_INDEX_H_
#define MOTIONQ_SEARCH_CLIP_INDEX_H_

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/histogram_distance.h"
#include "core/knn.h"
#include "core/symbol.h"

namespace motionq::search {

using Tags = std::vector<std::pair<std::string, std::string>>;

// What the index keeps per clip besides its histogram.
struct IndexedClipInfo {
  std::int64_t clip_id = 0;
  std::string name;
  std::string label;
  std::string subject;
  Tags tags;
  Histogram histogram{};
  // Per-window features normalised under the index's codebook, for DTW re-ranking without a
  // database read per candidate; shared, never modified. Null when not loaded.
  std::shared_ptr<const FeatureMatrix> features;
};

// Exact-match restriction of a search; an unset field matches everything.
struct IndexFilter {
  std::optional<std::string> label;
  std::optional<std::string> subject;
  Tags tags;  // every key=value must be present on the clip

  bool empty() const { return !label && !subject && tags.empty(); }
  bool Matches(const IndexedClipInfo& clip) const;
};

struct IndexHit {
  std::shared_ptr<const IndexedClipInfo> clip;  // never null; shared with the index
  double distance = 0;
};

struct IndexSearch {
  Histogram query{};
  int k = 10;
  HistogramMetric metric = HistogramMetric::kChiSquare;
  IndexFilter filter;
  std::optional<std::int64_t> exclude;  // e.g. the query clip itself
};

class ClipIndex {
 public:
  // Replaces the whole content (start-up, codebook switch).
  void Reset(std::int64_t codebook_version, std::vector<IndexedClipInfo> clips);
  // Adds the clip, or replaces the entry with the same id.
  void Upsert(IndexedClipInfo clip);
  // False when the id was not indexed.
  bool Remove(std::int64_t clip_id);

  // Null when the id is not indexed. The entry stays valid after a later Upsert or Remove.
  std::shared_ptr<const IndexedClipInfo> Find(std::int64_t clip_id) const;
  // The k nearest clips, closest first, ties by smaller id.
  std::vector<IndexHit> Search(const IndexSearch& search) const;

  std::size_t size() const;
  std::int64_t codebook_version() const;

 private:
  void UpsertLocked(IndexedClipInfo clip);
  std::shared_lock<std::shared_mutex> ReaderLock() const;

  // Held by a writer from before it waits for `mutex_` until it is done; readers take and
  // release it before their shared lock, so a waiting writer holds new readers back.
  mutable std::mutex writer_gate_;
  mutable std::shared_mutex mutex_;
  std::int64_t codebook_version_ = 0;
  HistogramIndex histograms_;  // the same ids as `clips_`
  std::unordered_map<std::int64_t, std::shared_ptr<const IndexedClipInfo>> clips_;
};

}  // namespace motionq::search

#endif  // MOTIONQ_SEARCH_CLIP_INDEX_H_
