#include "server/histogram_index.h"

#include <algorithm>
#include <mutex>
#include <span>

namespace motionq::server {

bool IndexFilter::Matches(const IndexedClipInfo& clip) const {
  if (label && clip.label != *label) return false;
  if (subject && clip.subject != *subject) return false;
  for (const auto& wanted : tags) {
    if (std::find(clip.tags.begin(), clip.tags.end(), wanted) == clip.tags.end()) return false;
  }
  return true;
}

void SharedHistogramIndex::Reset(std::int64_t codebook_version,
                                 std::vector<IndexedClipInfo> clips) {
  std::unique_lock lock(mutex_);
  codebook_version_ = codebook_version;
  histograms_.clear();
  ids_.clear();
  clips_.clear();
  row_of_.clear();
  histograms_.reserve(clips.size() * kSymbolCount);
  ids_.reserve(clips.size());
  clips_.reserve(clips.size());
  row_of_.reserve(clips.size());
  for (auto& clip : clips) AppendLocked(std::move(clip));
}

void SharedHistogramIndex::AppendLocked(IndexedClipInfo clip) {
  if (auto it = row_of_.find(clip.clip_id); it != row_of_.end()) {
    const std::size_t row = it->second;
    std::copy(clip.histogram.begin(), clip.histogram.end(),
              histograms_.begin() + row * kSymbolCount);
    clips_[row] = std::move(clip);
    return;
  }
  row_of_.emplace(clip.clip_id, ids_.size());
  ids_.push_back(clip.clip_id);
  histograms_.insert(histograms_.end(), clip.histogram.begin(), clip.histogram.end());
  clips_.push_back(std::move(clip));
}

void SharedHistogramIndex::Upsert(IndexedClipInfo clip) {
  std::unique_lock lock(mutex_);
  AppendLocked(std::move(clip));
}

bool SharedHistogramIndex::Remove(std::int64_t clip_id) {
  std::unique_lock lock(mutex_);
  auto it = row_of_.find(clip_id);
  if (it == row_of_.end()) return false;
  const std::size_t row = it->second;
  const std::size_t last = ids_.size() - 1;
  row_of_.erase(it);
  if (row != last) {
    // Move the last row into the hole so the arrays stay contiguous.
    std::copy_n(histograms_.begin() + last * kSymbolCount, kSymbolCount,
                histograms_.begin() + row * kSymbolCount);
    ids_[row] = ids_[last];
    clips_[row] = std::move(clips_[last]);
    row_of_[ids_[row]] = row;
  }
  histograms_.resize(last * kSymbolCount);
  ids_.pop_back();
  clips_.pop_back();
  return true;
}

std::optional<IndexedClipInfo> SharedHistogramIndex::Find(std::int64_t clip_id) const {
  std::shared_lock lock(mutex_);
  auto it = row_of_.find(clip_id);
  if (it == row_of_.end()) return std::nullopt;
  return clips_[it->second];
}

std::vector<IndexHit> SharedHistogramIndex::Search(const IndexSearch& search) const {
  // Rows are floats: round the query the same way so that a clip's own histogram is at
  // distance exactly 0.
  Histogram query;
  for (int bin = 0; bin < kSymbolCount; ++bin) query[bin] = static_cast<float>(search.query[bin]);

  std::shared_lock lock(mutex_);
  std::vector<Neighbor> neighbors;
  if (search.filter.empty()) {
    neighbors =
        NearestHistograms(histograms_, ids_, query, search.k, search.metric, search.exclude);
  } else {
    std::vector<float> histograms;
    std::vector<std::int64_t> ids;
    for (std::size_t row = 0; row < clips_.size(); ++row) {
      if (!search.filter.Matches(clips_[row])) continue;
      ids.push_back(ids_[row]);
      histograms.insert(histograms.end(), histograms_.begin() + row * kSymbolCount,
                        histograms_.begin() + (row + 1) * kSymbolCount);
    }
    neighbors = NearestHistograms(histograms, ids, query, search.k, search.metric, search.exclude);
  }
  std::vector<IndexHit> hits;
  hits.reserve(neighbors.size());
  for (const Neighbor& neighbor : neighbors) {
    hits.push_back({clips_[row_of_.at(neighbor.id)], neighbor.distance});
  }
  return hits;
}

std::size_t SharedHistogramIndex::size() const {
  std::shared_lock lock(mutex_);
  return ids_.size();
}

std::int64_t SharedHistogramIndex::codebook_version() const {
  std::shared_lock lock(mutex_);
  return codebook_version_;
}

}  // namespace motionq::server
