#include "search/clip_index.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "core/histogram_distance.h"
#include "search/internal/exact_dtw_search.h"

namespace motionq::search {
namespace {

// Rows are floats: the query is rounded the same way, so a clip's own histogram is at distance
// exactly 0.
Histogram AsStored(const Histogram& histogram) {
  Histogram rounded;
  for (int bin = 0; bin < kSymbolCount; ++bin) rounded[bin] = static_cast<float>(histogram[bin]);
  return rounded;
}

absl::Status Validate(const SearchQuery& query, const SearchOptions& options) {
  if (options.k < 1 || options.k > kMaxK) {
    return absl::InvalidArgumentError(
        absl::StrCat("k must be between 1 and ", kMaxK, ", not ", options.k));
  }
  if (!(options.band_fraction >= 0 && options.band_fraction <= 1)) {
    return absl::InvalidArgumentError(
        absl::StrCat("the DTW band must be between 0 and 1, not ", options.band_fraction));
  }
  if (options.candidates < 0) {
    return absl::InvalidArgumentError("the number of candidates cannot be negative");
  }
  if (options.threads < 0) {
    return absl::InvalidArgumentError("the number of search threads cannot be negative");
  }
  if (options.rerank == Rerank::kDtwFeatures && query.features.empty()) {
    return absl::InvalidArgumentError("the query has no window features to compare by DTW");
  }
  if (options.rerank == Rerank::kDtwSymbols && query.symbols.empty()) {
    return absl::InvalidArgumentError("the query has no symbols to compare by DTW");
  }
  return absl::OkStatus();
}

}  // namespace

std::shared_lock<std::shared_mutex> ClipIndex::ReaderLock() const {
  { std::lock_guard gate(writer_gate_); }
  return std::shared_lock(mutex_);
}

void ClipIndex::Reset(std::int64_t codebook_version, std::vector<IndexedClipInfo> clips) {
  std::lock_guard gate(writer_gate_);
  std::unique_lock lock(mutex_);
  codebook_version_ = codebook_version;
  histograms_ = HistogramIndex();
  summaries_.Clear();
  clips_.clear();
  clips_.reserve(clips.size());
  // In id order, each histogram is appended.
  std::sort(clips.begin(), clips.end(), [](const IndexedClipInfo& a, const IndexedClipInfo& b) {
    return a.clip_id < b.clip_id;
  });
  summaries_.Reserve(clips);
  for (auto& clip : clips) UpsertLocked(std::move(clip));
}

void ClipIndex::UpsertLocked(IndexedClipInfo clip) {
  const std::int64_t id = clip.clip_id;
  histograms_.Remove(id).IgnoreError();               // NotFound for a new clip: nothing to replace
  histograms_.Add(id, clip.histogram).IgnoreError();  // finite (quantized), and absent now
  auto stored = std::make_shared<const IndexedClipInfo>(std::move(clip));
  summaries_.Add(*stored);
  clips_.insert_or_assign(id, std::move(stored));
}

void ClipIndex::Upsert(IndexedClipInfo clip) {
  std::lock_guard gate(writer_gate_);
  std::unique_lock lock(mutex_);
  UpsertLocked(std::move(clip));
}

bool ClipIndex::Remove(std::int64_t clip_id) {
  std::lock_guard gate(writer_gate_);
  std::unique_lock lock(mutex_);
  if (clips_.erase(clip_id) == 0) return false;
  histograms_.Remove(clip_id).IgnoreError();  // present: it mirrors `clips_`
  summaries_.Remove(clip_id);
  return true;
}

std::shared_ptr<const IndexedClipInfo> ClipIndex::Find(std::int64_t clip_id) const {
  std::shared_lock lock = ReaderLock();
  auto it = clips_.find(clip_id);
  if (it == clips_.end()) return nullptr;
  return it->second;
}

absl::StatusOr<std::vector<SearchHit>> ClipIndex::Search(const SearchQuery& query,
                                                         const SearchOptions& options,
                                                         SearchStats* stats) const {
  if (absl::Status status = Validate(query, options); !status.ok()) return status;
  std::shared_lock lock = ReaderLock();
  if (options.rerank == Rerank::kNone) return HistogramSearch(query, options, options.k);
  return DtwSearch(query, options, stats);
}

std::vector<SearchHit> ClipIndex::HistogramSearch(const SearchQuery& query,
                                                  const SearchOptions& options, int k) const {
  std::function<bool(std::int64_t)> admit;
  if (!options.filter.empty()) {
    admit = [&](std::int64_t id) { return options.filter.Matches(*clips_.at(id)); };
  }
  const std::vector<Neighbor> neighbors =
      histograms_.Search(AsStored(query.histogram), k, options.metric, options.exclude, admit);
  std::vector<SearchHit> hits;
  hits.reserve(neighbors.size());
  for (const Neighbor& neighbor : neighbors) {
    hits.push_back({clips_.at(neighbor.id), neighbor.distance, neighbor.distance});
  }
  return hits;
}

std::vector<SearchHit> ClipIndex::DtwSearch(const SearchQuery& query, const SearchOptions& options,
                                            SearchStats* stats) const {
  const bool symbols = options.rerank == Rerank::kDtwSymbols;
  const int cores = pool_.helpers() + 1;
  const int threads = options.threads == 0 ? cores : std::min(options.threads, cores);
  std::vector<internal::ScreenedClip> screened;
  const auto admitted = [&](const internal::ScreenedClip& screened_clip) {
    return options.exclude != screened_clip.id && options.filter.Matches(*screened_clip.clip);
  };
  const bool approximate = options.candidates > 0;
  if (approximate) {
    // The nearest by profile distance, visited in that order (so the k-th distance falls early).
    const std::size_t shortlist = std::max(options.k, options.candidates);
    if (symbols) {
      summaries_.NearestBySymbolProfile(query.symbols, shortlist, admitted, pool_, threads,
                                        screened);
    } else {
      summaries_.NearestByFeatureProfile(query.features, shortlist, admitted, pool_, threads,
                                         screened);
    }
  } else {
    screened.reserve(summaries_.size());
    if (symbols) {
      summaries_.SymbolBounds(query.symbols, options.band_fraction, screened, pool_, threads);
    } else {
      summaries_.FeatureBounds(query.features, options.band_fraction, screened, pool_, threads);
    }
  }
  const internal::ScreenedBounds bounds =
      approximate ? internal::ScreenedBounds::kVisitOrder : internal::ScreenedBounds::kLowerBounds;
  std::vector<Neighbor> neighbors;
  if (symbols) {
    neighbors = internal::ExactDtwSearch<Symbol>(
        query.symbols, screened, bounds, options.k, options.band_fraction,
        [&](const internal::ScreenedClip& screened_clip) {
          return approximate || admitted(screened_clip)
                     ? std::span<const Symbol>(screened_clip.clip->symbols)
                     : std::span<const Symbol>();
        },
        pool_, threads, stats);
  } else {
    neighbors = internal::ExactDtwSearch<FeaturePoint>(
        query.features, screened, bounds, options.k, options.band_fraction,
        [&](const internal::ScreenedClip& screened_clip) {
          return approximate || admitted(screened_clip)
                     ? std::span<const FeaturePoint>(screened_clip.clip->features)
                     : std::span<const FeaturePoint>();
        },
        pool_, threads, stats);
  }
  const Histogram stored_query = AsStored(query.histogram);
  std::vector<SearchHit> hits;
  hits.reserve(neighbors.size());
  for (const Neighbor& neighbor : neighbors) {
    std::shared_ptr<const IndexedClipInfo> clip = clips_.at(neighbor.id);
    const double histogram =
        HistogramDistance(stored_query, AsStored(clip->histogram), options.metric);
    hits.push_back({std::move(clip), neighbor.distance, histogram});
  }
  return hits;
}

absl::StatusOr<std::vector<SegmentMatch>> ClipIndex::FindSegments(
    const SearchQuery& query, const SegmentSearchOptions& options,
    SegmentSearchStats* stats) const {
  std::vector<std::shared_ptr<const IndexedClipInfo>> clips;
  if (options.clip_id) {
    if (std::shared_ptr<const IndexedClipInfo> clip = Find(*options.clip_id)) clips.push_back(clip);
  } else {
    std::shared_lock lock = ReaderLock();
    clips.reserve(clips_.size());
    for (const auto& [id, clip] : clips_) clips.push_back(clip);
  }
  // The entries stay valid without the lock; the search sees the index as it was.
  return search::FindSegments(query, clips, options, stats);
}

std::size_t ClipIndex::size() const {
  std::shared_lock lock = ReaderLock();
  return clips_.size();
}

std::int64_t ClipIndex::codebook_version() const {
  std::shared_lock lock = ReaderLock();
  return codebook_version_;
}

}  // namespace motionq::search
