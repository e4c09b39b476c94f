#include "search/query.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "util/option_names.h"

namespace motionq::search {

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

}  // namespace motionq::search
