#include "core/retrieval.h"

#include <algorithm>
#include <limits>

#include "absl/strings/str_cat.h"
#include "util/option_names.h"

namespace motionq {

static_assert(kRerankNames[static_cast<int>(Rerank::kNone)].name == "none" &&
              kRerankNames[static_cast<int>(Rerank::kDtwFeatures)].name == "dtw-features" &&
              kRerankNames[static_cast<int>(Rerank::kDtwSymbols)].name == "dtw-symbols");

std::string_view RerankName(Rerank rerank) {
  const auto index = static_cast<std::size_t>(rerank);
  return index < kRerankNames.size() ? kRerankNames[index].name : "unknown";
}

absl::StatusOr<Rerank> ParseRerank(std::string_view name) {
  const int index = FindOptionName(kRerankNames, name);
  if (index < 0) {
    return absl::InvalidArgumentError(absl::StrCat("unknown re-ranking '", std::string(name),
                                                   "' (expected ", OptionNameList(kRerankNames),
                                                   ")"));
  }
  return static_cast<Rerank>(index);
}

std::vector<RescoredCandidate> RerankByDtw(std::span<const Neighbor> candidates,
                                           const CandidateDtw& dtw_distance, int k,
                                           const DtwOptions& dtw) {
  std::vector<RescoredCandidate> scored;
  if (k <= 0) return scored;
  auto before = [candidates](const RescoredCandidate& a, const RescoredCandidate& b) {
    return a.distance < b.distance ||
           (a.distance == b.distance && candidates[a.candidate].id < candidates[b.candidate].id);
  };
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    DtwOptions options = dtw;
    // Once k are scored, a candidate only matters if it can beat the k-th best.
    if (static_cast<int>(scored.size()) >= k) {
      options.abandon_above = std::min(options.abandon_above, scored[k - 1].distance);
    }
    const RescoredCandidate scored_candidate{i, dtw_distance(i, options)};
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
  const auto dtw_distance = [&](std::size_t candidate, const DtwOptions& dtw) {
    const RetrievalItem& item = items_.at(candidates[candidate].id);  // mirrors histograms_
    return options.rerank == Rerank::kDtwSymbols ? DtwDistance(query.symbols, item.symbols, dtw)
                                                 : DtwDistance(query.features, item.features, dtw);
  };
  std::vector<Neighbor> neighbors;
  for (const RescoredCandidate& rescored : RerankByDtw(candidates, dtw_distance, k, options.dtw)) {
    neighbors.push_back({candidates[rescored.candidate].id, rescored.distance});
  }
  return neighbors;
}

}  // namespace motionq
