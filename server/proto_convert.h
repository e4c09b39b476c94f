// Conversions between the motionq.v1 messages and the engine's and core's value types.
//
// Request-side conversions validate: an out-of-range enum or a malformed page token is an
// INVALID_ARGUMENT naming the field. Pure functions, thread-safe.
#ifndef MOTIONQ_SERVER_PROTO_CONVERT_H_
#define MOTIONQ_SERVER_PROTO_CONVERT_H_

#include <cstdint>
#include <span>
#include <string>

#include "absl/status/statusor.h"
#include "core/histogram_distance.h"
#include "core/stick_figures.h"
#include "core/symbol.h"
#include "engine/motion_engine.h"
#include "motionq/v1/common.pb.h"
#include "motionq/v1/query.pb.h"
#include "search/clip_index.h"
#include "search/query.h"
#include "storage/motion_store.h"

namespace motionq::server {

void ToProto(const Histogram& histogram, v1::Histogram* proto);
void ToProto(std::span<const SymbolRun> runs,
             google::protobuf::RepeatedPtrField<v1::SymbolRun>* proto);
void ToProto(const engine::ClipDetails& clip, v1::ClipSummary* proto);
void ToProto(const engine::SearchResult& result, const engine::SearchParams& params,
             v1::SearchResponse* proto);

Tags TagsFromProto(const google::protobuf::RepeatedPtrField<v1::Tag>& tags);
storage::ClipFilter StorageFilterFromProto(const v1::ClipFilter& filter);
search::IndexFilter IndexFilterFromProto(const v1::ClipFilter& filter);

absl::StatusOr<HistogramMetric> MetricFromProto(v1::Metric metric);
v1::Metric MetricToProto(HistogramMetric metric);
absl::StatusOr<search::Rerank> RerankFromProto(v1::Rerank rerank);
v1::Rerank RerankToProto(search::Rerank rerank);

// Defaults and caps applied: top_k 0 -> 10, at most 1000.
absl::StatusOr<engine::SearchParams> SearchParamsFromProto(const v1::SearchOptions& options);
// ExampleMetadata.query_poses into `params`; INVALID_ARGUMENT above engine::kMaxPoses.
absl::Status SetQueryPoses(std::uint32_t query_poses, engine::SearchParams& params);

// Defaults and caps applied: top_k and matches_per_clip 0 -> 10, at most 1000; zero ratios and
// band -> the library defaults. INVALID_ARGUMENT naming the field for a value out of range.
absl::StatusOr<search::SegmentSearchOptions> SegmentOptionsFromProto(
    const v1::SegmentOptions& options);
void ToProto(const engine::SegmentResult& result, v1::FindSegmentsResponse* proto);
void ToProto(const StickFigures& figures, v1::StickFigures* proto);

// Page tokens are the decimal id of the last clip of the previous page; "" is the start.
std::string PageTokenOf(std::int64_t after_id);
absl::StatusOr<std::int64_t> AfterIdOfPageToken(const std::string& token);

absl::StatusOr<engine::ClipFormat> ClipFormatFromProto(v1::ClipFormat format);
v1::ClipFormat ClipFormatToProto(engine::ClipFormat format);

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_PROTO_CONVERT_H_
