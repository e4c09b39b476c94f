// Names a flag's value may take, each with the old spelling it replaced (still accepted on
// input, never printed); and the one table of histogram metric and re-ranking names that every
// command line, report and JSON output spells them from: core (HistogramMetric), search
// (Rerank), the tools and the motionq CLI (motionq.v1.Metric, motionq.v1.Rerank).
//
// Dependency-free (the standard library only), so that the client, which otherwise depends on
// the generated proto code alone, can use it. Constants and pure functions; thread-safe.
#ifndef MOTIONQ_UTIL_OPTION_NAMES_H_
#define MOTIONQ_UTIL_OPTION_NAMES_H_

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace motionq {

struct OptionName {
  std::string_view name;
  std::string_view old_name = {};  // an earlier spelling still accepted; empty if none
};

// In the order of core's HistogramMetric; motionq.v1.Metric is this index plus one.
inline constexpr std::array<OptionName, 4> kMetricNames = {
    {{"l1"}, {"l2"}, {"chi-square", "chi2"}, {"intersection"}}};
// In the order of search::Rerank; motionq.v1.Rerank is this index plus one.
inline constexpr std::array<OptionName, 3> kRerankNames = {
    {{"none"}, {"dtw-features"}, {"dtw-symbols"}}};

// In the order of search::SegmentSequence; motionq.v1.SegmentSequence is this index plus one.
inline constexpr std::array<OptionName, 2> kSegmentSequenceNames = {{{"features"}, {"symbols"}}};

// The index of the entry whose name or old name is `text`; -1 if there is none.
int FindOptionName(std::span<const OptionName> names, std::string_view text);

// The enumerator `first + i` for the entry i of `names` that `text` names; nullopt if none.
// (core's enums number the entries from 0, motionq.v1's from 1.)
template <typename Enum>
std::optional<Enum> FindOption(std::span<const OptionName> names, std::string_view text,
                               int first = 0) {
  const int index = FindOptionName(names, text);
  if (index < 0) return std::nullopt;
  return static_cast<Enum>(first + index);
}

// "l1, l2, chi-square or intersection".
std::string OptionNameList(std::span<const OptionName> names);

}  // namespace motionq

#endif  // MOTIONQ_UTIL_OPTION_NAMES_H_
