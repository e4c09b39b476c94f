#include "client/cli/proto_text.h"

#include <google/protobuf/util/time_util.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/symbol_names.h"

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

void WriteHistogramJson(client::JsonWriter& json, const v1::Histogram& histogram) {
  const client::HistogramBins bins = HistogramBinsOf(histogram);
  json.BeginObject();
  for (int s = 0; s < client::kSymbolCount; ++s) json.Key(client::SymbolName(s)).Double(bins[s]);
  json.EndObject();
}

void WriteSymbolsJson(client::JsonWriter& json, const SymbolRuns& runs) {
  json.BeginArray();
  for (const v1::SymbolRun& run : runs) {
    json.BeginObject()
        .Key("symbol")
        .String(client::SymbolName(run.symbol()))
        .Key("length")
        .Uint(run.length())
        .EndObject();
  }
  json.EndArray();
}

void WriteClipMembersJson(client::JsonWriter& json, const v1::ClipSummary& clip) {
  json.Key("id").Int(clip.clip_id());
  json.Key("name").String(clip.name());
  json.Key("label").String(clip.label());
  json.Key("subject").String(clip.subject());
  json.Key("tags").BeginObject();
  for (const v1::Tag& tag : clip.tags()) json.Key(tag.key()).String(tag.value());
  json.EndObject();
  json.Key("fps").Double(clip.fps());
  json.Key("frames").Uint(clip.frame_count());
  json.Key("duration_seconds").Double(clip.frame_count() / (clip.fps() > 0 ? clip.fps() : 120.0));
  json.Key("windows").Uint(clip.window_count());
  json.Key("skeleton_id").Int(clip.skeleton_id());
  json.Key("created_at");
  if (clip.has_created_at()) {
    json.String(google::protobuf::util::TimeUtil::ToString(clip.created_at()));
  } else {
    json.Null();
  }
  json.Key("codebook_version").Int(clip.codebook_version());
  json.Key("histogram");
  WriteHistogramJson(json, clip.histogram());
}

absl::string_view MetricName(v1::Metric metric) {
  switch (metric) {
    case v1::METRIC_L1:
      return "l1";
    case v1::METRIC_L2:
      return "l2";
    case v1::METRIC_CHI_SQUARE:
      return "chi2";
    case v1::METRIC_INTERSECTION:
      return "intersection";
    default:
      return "default";
  }
}

absl::StatusOr<v1::Metric> ParseMetric(absl::string_view name) {
  for (v1::Metric metric :
       {v1::METRIC_CHI_SQUARE, v1::METRIC_L1, v1::METRIC_L2, v1::METRIC_INTERSECTION}) {
    if (name == MetricName(metric)) return metric;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("--metric: expected chi2, l1, l2 or intersection, got \"", name, "\""));
}

absl::string_view RerankName(v1::Rerank rerank) {
  switch (rerank) {
    case v1::RERANK_NONE:
      return "none";
    case v1::RERANK_DTW_FEATURES:
      return "dtw-features";
    case v1::RERANK_DTW_SYMBOLS:
      return "dtw-symbols";
    default:
      return "default";
  }
}

absl::StatusOr<v1::Rerank> ParseRerank(absl::string_view name) {
  for (v1::Rerank rerank : {v1::RERANK_NONE, v1::RERANK_DTW_FEATURES, v1::RERANK_DTW_SYMBOLS}) {
    if (name == RerankName(rerank)) return rerank;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("--rerank: expected none, dtw-features or dtw-symbols, got \"", name, "\""));
}

}  // namespace motionq::cli
