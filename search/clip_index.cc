#include "search/clip_index.h"

#include <algorithm>
#include <functional>
#include <mutex>

namespace motionq::search {

bool IndexFilter::Matches(const IndexedClipInfo& clip) const {
  if (label && clip.label != *label) return false;
  if (subject && clip.subject != *subject) return false;
  for (const auto& wanted : tags) {
    if (std::find(clip.tags.begin(), clip.tags.end(), wanted) == clip.tags.end()) return false;
  }
  return true;
}

std::shared_lock<std::shared_mutex> ClipIndex::ReaderLock() const {
  { std::lock_guard gate(writer_gate_); }
  return std::shared_lock(mutex_);
}

void ClipIndex::Reset(std::int64_t codebook_version, std::vector<IndexedClipInfo> clips) {
  std::lock_guard gate(writer_gate_);
  std::unique_lock lock(mutex_);
  codebook_version_ = codebook_version;
  histograms_ = HistogramIndex();
  clips_.clear();
  clips_.reserve(clips.size());
  // In id order, each histogram is appended.
  std::sort(clips.begin(), clips.end(), [](const IndexedClipInfo& a, const IndexedClipInfo& b) {
    return a.clip_id < b.clip_id;
  });
  for (auto& clip : clips) UpsertLocked(std::move(clip));
}

void ClipIndex::UpsertLocked(IndexedClipInfo clip) {
  const std::int64_t id = clip.clip_id;
  histograms_.Remove(id).IgnoreError();               // NotFound for a new clip: nothing to replace
  histograms_.Add(id, clip.histogram).IgnoreError();  // finite (quantized), and absent now
  clips_.insert_or_assign(id, std::make_shared<const IndexedClipInfo>(std::move(clip)));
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
  return true;
}

std::shared_ptr<const IndexedClipInfo> ClipIndex::Find(std::int64_t clip_id) const {
  std::shared_lock lock = ReaderLock();
  auto it = clips_.find(clip_id);
  if (it == clips_.end()) return nullptr;
  return it->second;
}

std::vector<IndexHit> ClipIndex::Search(const IndexSearch& search) const {
  // Rows are floats: round the query the same way so that a clip's own histogram is at
  // distance exactly 0.
  Histogram query;
  for (int bin = 0; bin < kSymbolCount; ++bin) query[bin] = static_cast<float>(search.query[bin]);

  std::shared_lock lock = ReaderLock();
  std::function<bool(std::int64_t)> admit;
  if (!search.filter.empty()) {
    admit = [&](std::int64_t id) { return search.filter.Matches(*clips_.at(id)); };
  }
  const std::vector<Neighbor> neighbors =
      histograms_.Search(query, search.k, search.metric, search.exclude, admit);
  std::vector<IndexHit> hits;
  hits.reserve(neighbors.size());
  for (const Neighbor& neighbor : neighbors) {
    hits.push_back({clips_.at(neighbor.id), neighbor.distance});
  }
  return hits;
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
