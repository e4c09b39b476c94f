#include "core/retrieval.h"

#include <algorithm>
#include <limits>

#include "absl/strings/str_cat.h"

namespace motionq {

std::string_view RerankName(Rerank rerank) {
  switch (rerank) {
    case Rerank::kNone:
      return "none";
    case Rerank::kDtwFeatures:
      return "dtw-features";
    case Rerank::kDtwSymbols:
      return "dtw-symbols";
  }
  return "unknown";
}

absl::StatusOr<Rerank> ParseRerank(std::string_view name) {
  for (Rerank rerank : {Rerank::kNone, Rerank::kDtwFeatures, Rerank::kDtwSymbols}) {
    if (name == RerankName(rerank)) return rerank;
  }
  return absl::InvalidArgumentError(absl::StrCat("unknown re-ranking '", std::string(name),
                                                 "' (expected none, dtw-features or dtw-symbols)"));
}

std::vector<Neighbor> RerankByDtw(const RetrievalItem& query, std::span<const Neighbor> candidates,
                                  const std::function<const RetrievalItem*(std::int64_t)>& lookup,
                                  int k, Rerank rerank, const DtwOptions& dtw) {
  std::vector<Neighbor> scored;
  if (k <= 0) return scored;
  auto before = [](const Neighbor& a, const Neighbor& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
  };
  for (const Neighbor& candidate : candidates) {
    const RetrievalItem* item = lookup(candidate.id);
    if (item == nullptr) continue;
    DtwOptions options = dtw;
    // Once k are scored, a candidate only matters if it can beat the k-th best.
    if (static_cast<int>(scored.size()) >= k) {
      options.abandon_above = std::min(options.abandon_above, scored[k - 1].distance);
    }
    const double distance = rerank == Rerank::kDtwSymbols
                                ? DtwDistance(query.symbols, item->symbols, options)
                                : DtwDistance(query.features, item->features, options);
    Neighbor scored_candidate{candidate.id, distance};
    scored.insert(std::upper_bound(scored.begin(), scored.end(), scored_candidate, before),
                  scored_candidate);
  }
  // Abandoned candidates (+infinity) sort last; with fewer than k finite ones they still fill
  // the result so the caller sees every candidate it offered.
  if (static_cast<int>(scored.size()) > k) scored.resize(k);
  return scored;
}

absl::Status RetrievalIndex::Add(std::int64_t id, RetrievalItem item) {
  if (items_.contains(id)) return absl::AlreadyExistsError(absl::StrCat("clip ", id, " exists"));
  if (absl::Status status = histograms_.Add(id, item.histogram); !status.ok()) return status;
  items_.emplace(id, std::move(item));
  return absl::OkStatus();
}

std::vector<Neighbor> RetrievalIndex::Search(const RetrievalItem& query, int k,
                                             const RetrievalOptions& options,
                                             std::optional<std::int64_t> exclude) const {
  if (options.rerank == Rerank::kNone) {
    return histograms_.Search(query.histogram, k, options.metric, exclude);
  }
  const std::vector<Neighbor> candidates =
      histograms_.Search(query.histogram, std::max(k, options.candidates), options.metric, exclude);
  return RerankByDtw(
      query, candidates,
      [this](std::int64_t id) -> const RetrievalItem* {
        auto it = items_.find(id);
        return it == items_.end() ? nullptr : &it->second;
      },
      k, options.rerank, options.dtw);
}

}  // namespace motionq
