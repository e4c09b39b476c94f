#include "client/cli/proto_text.h"

#include <google/protobuf/util/time_util.h>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/symbol_names.h"
#include "util/option_names.h"

namespace motionq::cli {

std::string RunLengthText(const SymbolRuns& runs) {
  if (runs.empty()) return "(none)";
  return absl::StrJoin(runs, " ", [](std::string* out, const v1::SymbolRun& run) {
    absl::StrAppend(out, client::SymbolName(run.symbol()), "(", run.length(), ")");
  });
}

client::HistogramBins HistogramBinsOf(const v1::Histogram& histogram) {
  client::HistogramBins bins{};
  for (int s = 0; s < client::kSymbolCount && s < histogram.bins_size(); ++s) {
    bins[s] = histogram.bins(s);
  }
  return bins;
}

client::PoseStrip PoseStripOf(const v1::StickFigures& poses) {
  client::PoseStrip strip;
  for (const v1::PoseJoint& joint : poses.joints()) {
    const int part = joint.part() == v1::BODY_PART_UNSPECIFIED ? -1 : joint.part() - 1;
    strip.joints.push_back({.parent = joint.parent(), .part = part});
  }
  strip.up_axis = poses.up_axis() < 3 ? static_cast<int>(poses.up_axis()) : 1;
  strip.up_negative = poses.up_negative();
  for (const v1::Pose& pose : poses.poses()) {
    client::PoseStrip::Pose& out = strip.poses.emplace_back();
    out.seconds = pose.seconds();
    for (int i = 0; i + 2 < pose.positions_size(); i += 3) {
      out.positions.push_back({pose.positions(i), pose.positions(i + 1), pose.positions(i + 2)});
    }
  }
  return strip;
}

client::ClipPlot ClipPlotOf(const v1::GetClipResponse& response,
                            const v1::GetStatsResponse* stats) {
  const v1::ClipSummary& clip = response.clip();
  client::ClipPlot plot;
  plot.name = clip.name();
  plot.label = clip.label();
  plot.fps = clip.fps();
  plot.frame_count = clip.frame_count();
  plot.histogram = HistogramBinsOf(clip.histogram());
  for (const v1::SymbolRun& run : response.symbols()) {
    plot.runs.push_back({.symbol = run.symbol(), .length = run.length()});
  }
  if (stats != nullptr && stats->active_codebook_version() == clip.codebook_version()) {
    plot.window_seconds = stats->active_codebook().features().window_seconds();
    plot.stride_seconds = stats->active_codebook().features().stride_seconds();
  }
  return plot;
}

std::string HistogramText(const v1::Histogram& histogram) {
  const client::HistogramBins bins = HistogramBinsOf(histogram);
  std::string text;
  for (int s = 0; s < client::kSymbolCount; ++s) {
    absl::StrAppendFormat(&text, "%s%s %.1f%%", s > 0 ? "  " : "", client::SymbolName(s),
                          100 * bins[s]);
  }
  return text;
}

std::string DurationText(uint32_t frame_count, double fps) {
  return absl::StrFormat("%.2f s", frame_count / (fps > 0 ? fps : 120.0));
}

std::string ByteSizeText(uint64_t bytes) {
  if (bytes < 1024) return absl::StrCat(bytes, " bytes");
  const double kib = bytes / 1024.0;
  if (kib < 1024) return absl::StrFormat("%.1f KiB (%d bytes)", kib, bytes);
  return absl::StrFormat("%.1f MiB (%d bytes)", kib / 1024, bytes);
}

std::string JsonText(const Json& json) {
  return json.dump(-1, ' ', false, Json::error_handler_t::replace);
}

Json HistogramJson(const v1::Histogram& histogram) {
  const client::HistogramBins bins = HistogramBinsOf(histogram);
  Json json = Json::object();
  for (int s = 0; s < client::kSymbolCount; ++s) json[std::string(client::SymbolName(s))] = bins[s];
  return json;
}

Json SymbolsJson(const SymbolRuns& runs) {
  Json json = Json::array();
  for (const v1::SymbolRun& run : runs) {
    json.push_back(
        {{"symbol", std::string(client::SymbolName(run.symbol()))}, {"length", run.length()}});
  }
  return json;
}

absl::string_view ClipFormatText(v1::ClipFormat format) {
  switch (format) {
    case v1::CLIP_FORMAT_AMC:
      return "amc";
    case v1::CLIP_FORMAT_BVH:
      return "bvh";
    default:
      return "stored";
  }
}

absl::StatusOr<v1::ClipFormat> ParseClipFormat(absl::string_view name) {
  if (absl::EqualsIgnoreCase(name, "amc")) return v1::CLIP_FORMAT_AMC;
  if (absl::EqualsIgnoreCase(name, "bvh")) return v1::CLIP_FORMAT_BVH;
  return absl::InvalidArgumentError(absl::StrCat("unknown format '", name, "': amc or bvh"));
}

Json ClipJson(const v1::ClipSummary& clip) {
  Json tags = Json::object();
  for (const v1::Tag& tag : clip.tags()) tags[tag.key()] = tag.value();
  return {{"id", clip.clip_id()},
          {"name", clip.name()},
          {"label", clip.label()},
          {"subject", clip.subject()},
          {"tags", std::move(tags)},
          {"fps", clip.fps()},
          {"frames", clip.frame_count()},
          {"duration_seconds", clip.frame_count() / (clip.fps() > 0 ? clip.fps() : 120.0)},
          {"windows", clip.window_count()},
          {"format", ClipFormatText(clip.format())},
          {"skeleton_id", clip.skeleton_id()},
          {"created_at", clip.has_created_at()
                             ? Json(google::protobuf::util::TimeUtil::ToString(clip.created_at()))
                             : Json(nullptr)},
          {"codebook_version", clip.codebook_version()},
          {"histogram", HistogramJson(clip.histogram())}};
}

namespace {

// The name of entry `value - 1` of `names` ("default" for any other value): motionq.v1.Metric
// and motionq.v1.Rerank number their values as the name tables do, from 1.
absl::string_view NameOf(std::span<const OptionName> names, int value) {
  if (value < 1 || value > static_cast<int>(names.size())) return "default";
  const std::string_view name = names[value - 1].name;
  return absl::string_view(name.data(), name.size());
}

template <typename Enum>
absl::StatusOr<Enum> ValueNamed(std::span<const OptionName> names, absl::string_view flag,
                                absl::string_view name) {
  if (auto value = FindOption<Enum>(names, std::string_view(name.data(), name.size()), 1)) {
    return *value;
  }
  return absl::InvalidArgumentError(
      absl::StrCat(flag, ": expected ", OptionNameList(names), ", got \"", name, "\""));
}

}  // namespace

absl::string_view MetricName(v1::Metric metric) { return NameOf(kMetricNames, metric); }

absl::StatusOr<v1::Metric> ParseMetric(absl::string_view name) {
  return ValueNamed<v1::Metric>(kMetricNames, "--metric", name);
}

absl::string_view RerankName(v1::Rerank rerank) { return NameOf(kRerankNames, rerank); }

absl::StatusOr<v1::Rerank> ParseRerank(absl::string_view name) {
  return ValueNamed<v1::Rerank>(kRerankNames, "--rerank", name);
}

static_assert(kMetricNames[v1::METRIC_L1 - 1].name == "l1" &&
              kMetricNames[v1::METRIC_L2 - 1].name == "l2" &&
              kMetricNames[v1::METRIC_CHI_SQUARE - 1].name == "chi-square" &&
              kMetricNames[v1::METRIC_INTERSECTION - 1].name == "intersection" &&
              kMetricNames.size() == v1::Metric_MAX);
static_assert(kRerankNames[v1::RERANK_NONE - 1].name == "none" &&
              kRerankNames[v1::RERANK_DTW_FEATURES - 1].name == "dtw-features" &&
              kRerankNames[v1::RERANK_DTW_SYMBOLS - 1].name == "dtw-symbols" &&
              kRerankNames.size() == v1::Rerank_MAX);

}  // namespace motionq::cli
