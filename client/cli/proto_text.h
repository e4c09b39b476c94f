// Text and JSON renderings of the service messages, shared by the CLI commands so that every
// command prints a clip, a histogram or a symbol sequence the same way. Pure functions;
// thread-safe.
#ifndef MOTIONQ_CLIENT_CLI_PROTO_TEXT_H_
#define MOTIONQ_CLIENT_CLI_PROTO_TEXT_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "client/svg_plot.h"
#include "google/protobuf/repeated_field.h"
#include "motionq/v1/admin.pb.h"
#include "motionq/v1/common.pb.h"
#include "motionq/v1/ingest.pb.h"
#include "nlohmann/json.hpp"

namespace motionq::cli {

using SymbolRuns = google::protobuf::RepeatedPtrField<v1::SymbolRun>;
// JSON values keep their members in the order they were added.
using Json = nlohmann::ordered_json;

// "L(3) TAL(5) AL(2)"; "(none)" when empty.
std::string RunLengthText(const SymbolRuns& runs);
// "null 4.2%  T 0.0%  A 12.5%  ..."
std::string HistogramText(const v1::Histogram& histogram);
// The 8 bins (missing ones are 0).
client::HistogramBins HistogramBinsOf(const v1::Histogram& histogram);
// "2.63 s"
std::string DurationText(uint32_t frame_count, double fps);
// "1.5 MiB (1572864 bytes)"
std::string ByteSizeText(uint64_t bytes);

// A stored clip as a picture. The windows' timing is the active codebook's (from `stats`); a clip
// quantized by another version, or without `stats`, is drawn with its windows spread evenly.
client::ClipPlot ClipPlotOf(const v1::GetClipResponse& clip, const v1::GetStatsResponse* stats);

// The poses as a picture's strip; joints beyond a pose's positions are left out of that pose.
client::PoseStrip PoseStripOf(const v1::StickFigures& poses);

// One line of compact JSON; bytes that are not UTF-8 become U+FFFD, non-finite numbers null.
std::string JsonText(const Json& json);
// {"null": 0.04, "T": 0, ...}
Json HistogramJson(const v1::Histogram& histogram);
// [{"symbol": "L", "length": 3}, ...]
Json SymbolsJson(const SymbolRuns& runs);
// {"id", "name", "label", "subject", "tags": {k: v}, "fps", "frames", "duration_seconds",
//  "windows", "skeleton_id", "created_at", "codebook_version", "histogram"}; callers may add
// members.
Json ClipJson(const v1::ClipSummary& clip);

// The names of util/option_names.h ("chi-square", ...); and back, old names included
// (INVALID_ARGUMENT for another name).
// "amc", "bvh"; "stored" for CLIP_FORMAT_UNSPECIFIED.
absl::string_view ClipFormatText(v1::ClipFormat format);
// "amc" or "bvh" (any case).
absl::StatusOr<v1::ClipFormat> ParseClipFormat(absl::string_view name);

absl::string_view MetricName(v1::Metric metric);
absl::StatusOr<v1::Metric> ParseMetric(absl::string_view name);
// "none", "dtw-features", "dtw-symbols"; and back.
absl::string_view RerankName(v1::Rerank rerank);
absl::StatusOr<v1::Rerank> ParseRerank(absl::string_view name);

}  // namespace motionq::cli

#endif  // MOTIONQ_CLIENT_CLI_PROTO_TEXT_H_
