// The in-memory search index: every stored clip under the active codebook (search/indexed_clip.h)
// and the three searches over them (search/query.h).
//
// Histograms live in core/knn's HistogramIndex (contiguous bin-major float blocks), so a
// histogram search over 100,000 clips is one vectorised pass. Exact DTW searches screen every
// clip by its segment summary (internal/segment_summaries.h), then visit the survivors from the
// lowest bound up through LB_Keogh and early-abandoning DTW (internal/exact_dtw_search.h). A
// filter is checked only for clips that survive the cheaper bounds. A search that asks for more
// than one thread shares its work with the index's pool of helper threads (one per further
// core), which concurrent searches share too.
//
// Thread safety: all methods may be called concurrently. Searches take a shared lock;
// Upsert/Remove/Reset take an exclusive one, so a search sees the index either before or after
// a change, never half of it. Writers are not starved by a steady stream of searches (glibc's
// rwlock prefers readers): a writer first takes `writer_gate_`, which new readers pass through.
// The index does not talk to storage: the caller updates it after its database write commits,
// and serialises those updates with the writes themselves, so the index order of changes
// matches the database's.
#ifndef MOTIONQ_SEARCH_CLIP_INDEX_H_
#define MOTIONQ_SEARCH_CLIP_INDEX_H_

#include <cstdint>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <unordered_map>
#include <vector>

#include "absl/status/statusor.h"
#include "core/knn.h"
#include "search/indexed_clip.h"
#include "search/internal/segment_summaries.h"
#include "search/query.h"
#include "search/subsequence_search.h"
#include "util/parallel.h"

namespace motionq::search {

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

  // The k nearest clips under `options`, closest first, ties by smaller id. INVALID_ARGUMENT
  // for k outside 1..kMaxK, a band outside [0, 1], negative candidates, or a DTW ranking whose
  // query lacks the sequence it compares. `stats`, when given, receives the exact DTW
  // search's work (counts are added).
  absl::StatusOr<std::vector<SearchHit>> Search(const SearchQuery& query,
                                                const SearchOptions& options,
                                                SearchStats* stats = nullptr) const;

  // Segment search (search/subsequence_search.h) over every indexed clip.
  absl::StatusOr<std::vector<SegmentMatch>> FindSegments(const SearchQuery& query,
                                                         const SegmentSearchOptions& options,
                                                         SegmentSearchStats* stats = nullptr) const;

  std::size_t size() const;
  std::int64_t codebook_version() const;

 private:
  void UpsertLocked(IndexedClipInfo clip);
  std::shared_lock<std::shared_mutex> ReaderLock() const;
  std::vector<SearchHit> HistogramSearch(const SearchQuery& query, const SearchOptions& options,
                                         int k) const;
  std::vector<SearchHit> DtwSearch(const SearchQuery& query, const SearchOptions& options,
                                   SearchStats* stats) const;

  // Held by a writer from before it waits for `mutex_` until it is done; readers take and
  // release it before their shared lock, so a waiting writer holds new readers back.
  mutable std::mutex writer_gate_;
  mutable std::shared_mutex mutex_;
  std::int64_t codebook_version_ = 0;
  // The same ids as `clips_`.
  HistogramIndex histograms_;
  internal::SegmentSummaries summaries_;
  std::unordered_map<std::int64_t, std::shared_ptr<const IndexedClipInfo>> clips_;
  // Helpers for searches that ask for more than one thread: one per further core.
  mutable WorkerPool pool_{UsableCores() - 1};
};

}  // namespace motionq::search

#endif  // MOTIONQ_SEARCH_CLIP_INDEX_H_
