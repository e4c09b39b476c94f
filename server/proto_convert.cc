#include "server/proto_convert.h"

#include <algorithm>
#include <charconv>

#include "absl/strings/str_cat.h"
#include "google/protobuf/util/time_util.h"
#include "util/status.h"

namespace motionq::server {
namespace {

constexpr int kDefaultTopK = 10;
// More candidates than this cost more than an exact search.
constexpr std::uint32_t kMaxRerankCandidates = 100000;

}  // namespace

void ToProto(const Histogram& histogram, v1::Histogram* proto) {
  proto->mutable_bins()->Assign(histogram.begin(), histogram.end());
}

void ToProto(std::span<const SymbolRun> runs,
             google::protobuf::RepeatedPtrField<v1::SymbolRun>* proto) {
  proto->Reserve(static_cast<int>(runs.size()));
  for (const SymbolRun& run : runs) {
    v1::SymbolRun* out = proto->Add();
    out->set_symbol(static_cast<v1::Symbol>(run.symbol));
    out->set_length(run.length);
  }
}

void ToProto(const engine::ClipDetails& clip, v1::ClipSummary* proto) {
  const storage::ClipRecord& record = clip.record;
  proto->set_clip_id(record.id);
  proto->set_name(record.metadata.name);
  proto->set_label(record.metadata.label);
  proto->set_subject(record.metadata.subject);
  for (const auto& [key, value] : record.metadata.tags) {
    v1::Tag* tag = proto->add_tags();
    tag->set_key(key);
    tag->set_value(value);
  }
  proto->set_fps(record.metadata.fps);
  proto->set_frame_count(static_cast<std::uint32_t>(record.metadata.frame_count));
  proto->set_skeleton_id(record.metadata.skeleton_id);
  *proto->mutable_created_at() =
      google::protobuf::util::TimeUtil::MillisecondsToTimestamp(record.created_at_unix_ms);
  proto->set_codebook_version(clip.codebook_version);
  ToProto(clip.histogram, proto->mutable_histogram());
  proto->set_window_count(static_cast<std::uint32_t>(record.window_count));
  proto->set_format(ClipFormatToProto(clip.format));
}

void ToProto(const engine::SearchResult& result, const engine::SearchParams& params,
             v1::SearchResponse* proto) {
  proto->mutable_hits()->Reserve(static_cast<int>(result.hits.size()));
  for (const search::SearchHit& hit : result.hits) {
    v1::SearchHit* out = proto->add_hits();
    out->set_clip_id(hit.clip->clip_id);
    out->set_name(hit.clip->name);
    out->set_label(hit.clip->label);
    out->set_distance(hit.distance);
    out->set_histogram_distance(hit.histogram_distance);
    ToProto(hit.clip->histogram, out->mutable_histogram());
  }
  ToProto(result.query_histogram, proto->mutable_query_histogram());
  proto->set_metric(MetricToProto(params.options.metric));
  proto->set_rerank(RerankToProto(params.options.rerank));
  proto->set_codebook_version(result.codebook_version);
  ToProto(result.query_runs, proto->mutable_query_symbols());
  if (result.query_poses) ToProto(*result.query_poses, proto->mutable_query_poses());
}

Tags TagsFromProto(const google::protobuf::RepeatedPtrField<v1::Tag>& tags) {
  Tags out;
  out.reserve(tags.size());
  for (const v1::Tag& tag : tags) out.emplace_back(tag.key(), tag.value());
  return out;
}

storage::ClipFilter StorageFilterFromProto(const v1::ClipFilter& filter) {
  storage::ClipFilter out;
  if (!filter.label().empty()) out.label = filter.label();
  if (!filter.subject().empty()) out.subject = filter.subject();
  out.tags = TagsFromProto(filter.tags());
  return out;
}

search::IndexFilter IndexFilterFromProto(const v1::ClipFilter& filter) {
  search::IndexFilter out;
  if (!filter.label().empty()) out.label = filter.label();
  if (!filter.subject().empty()) out.subject = filter.subject();
  out.tags = TagsFromProto(filter.tags());
  return out;
}

absl::StatusOr<HistogramMetric> MetricFromProto(v1::Metric metric) {
  switch (metric) {
    case v1::METRIC_UNSPECIFIED:
    case v1::METRIC_CHI_SQUARE:
      return HistogramMetric::kChiSquare;
    case v1::METRIC_L1:
      return HistogramMetric::kL1;
    case v1::METRIC_L2:
      return HistogramMetric::kL2;
    case v1::METRIC_INTERSECTION:
      return HistogramMetric::kIntersection;
    default:
      return absl::InvalidArgumentError(absl::StrCat("unknown metric ", static_cast<int>(metric)));
  }
}

v1::Metric MetricToProto(HistogramMetric metric) {
  switch (metric) {
    case HistogramMetric::kL1:
      return v1::METRIC_L1;
    case HistogramMetric::kL2:
      return v1::METRIC_L2;
    case HistogramMetric::kChiSquare:
      return v1::METRIC_CHI_SQUARE;
    case HistogramMetric::kIntersection:
      return v1::METRIC_INTERSECTION;
  }
  return v1::METRIC_UNSPECIFIED;
}

absl::StatusOr<search::Rerank> RerankFromProto(v1::Rerank rerank) {
  switch (rerank) {
    case v1::RERANK_NONE:
      return search::Rerank::kNone;
    case v1::RERANK_UNSPECIFIED:
    case v1::RERANK_DTW_FEATURES:
      return search::Rerank::kDtwFeatures;
    case v1::RERANK_DTW_SYMBOLS:
      return search::Rerank::kDtwSymbols;
    default:
      return absl::InvalidArgumentError(absl::StrCat("unknown rerank ", static_cast<int>(rerank)));
  }
}

v1::Rerank RerankToProto(search::Rerank rerank) {
  switch (rerank) {
    case search::Rerank::kNone:
      return v1::RERANK_NONE;
    case search::Rerank::kDtwFeatures:
      return v1::RERANK_DTW_FEATURES;
    case search::Rerank::kDtwSymbols:
      return v1::RERANK_DTW_SYMBOLS;
  }
  return v1::RERANK_UNSPECIFIED;
}

absl::StatusOr<engine::SearchParams> SearchParamsFromProto(const v1::SearchOptions& options) {
  engine::SearchParams params;
  search::SearchOptions& search = params.options;
  search.k = options.top_k() == 0
                 ? kDefaultTopK
                 : static_cast<int>(std::min<std::uint32_t>(options.top_k(), search::kMaxK));
  MOTIONQ_ASSIGN_OR_RETURN(search.metric, MetricFromProto(options.metric()));
  MOTIONQ_ASSIGN_OR_RETURN(search.rerank, RerankFromProto(options.rerank()));
  search.candidates =
      static_cast<int>(std::min<std::uint32_t>(options.rerank_candidates(), kMaxRerankCandidates));
  if (options.band() != 0) {
    if (!(options.band() > 0 && options.band() <= 1)) {
      return absl::InvalidArgumentError(
          absl::StrCat("band must be in (0, 1], or 0 for the default, not ", options.band()));
    }
    search.band_fraction = options.band();
  }
  search.filter = IndexFilterFromProto(options.filter());
  params.include_self = options.include_self();
  return params;
}

absl::Status SetQueryPoses(std::uint32_t query_poses, engine::SearchParams& params) {
  if (query_poses > engine::kMaxPoses) {
    return absl::InvalidArgumentError(
        absl::StrCat("query_poses must be 0..", engine::kMaxPoses, ", not ", query_poses));
  }
  params.query_poses = static_cast<int>(query_poses);
  return absl::OkStatus();
}

absl::StatusOr<search::SegmentSearchOptions> SegmentOptionsFromProto(
    const v1::SegmentOptions& options) {
  search::SegmentSearchOptions segments;
  const auto count = [](std::uint32_t value) {
    return value == 0 ? kDefaultTopK
                      : static_cast<int>(std::min<std::uint32_t>(value, search::kMaxK));
  };
  segments.k = count(options.top_k());
  segments.matches_per_clip = count(options.matches_per_clip());
  switch (options.sequence()) {
    case v1::SEGMENT_SEQUENCE_UNSPECIFIED:
    case v1::SEGMENT_SEQUENCE_FEATURES:
      segments.sequence = search::SegmentSequence::kFeatures;
      break;
    case v1::SEGMENT_SEQUENCE_SYMBOLS:
      segments.sequence = search::SegmentSequence::kSymbols;
      break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("unknown segment sequence ", static_cast<int>(options.sequence())));
  }
  if (options.min_length() != 0) {
    if (!(options.min_length() > 0 && options.min_length() <= 1)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "min_length must be in (0, 1], or 0 for the default, not ", options.min_length()));
    }
    segments.min_length_ratio = options.min_length();
  }
  if (options.max_length() != 0) {
    if (!(options.max_length() >= 1 && options.max_length() <= search::kMaxLengthRatioLimit)) {
      return absl::InvalidArgumentError(
          absl::StrCat("max_length must be in [1, ", search::kMaxLengthRatioLimit,
                       "], or 0 for the default, not ", options.max_length()));
    }
    segments.max_length_ratio = options.max_length();
  }
  if (options.band() != 0) {
    if (!(options.band() > 0 && options.band() <= 1)) {
      return absl::InvalidArgumentError(
          absl::StrCat("band must be in (0, 1], or 0 for the default, not ", options.band()));
    }
    segments.band_fraction = options.band();
  }
  if (options.has_max_distance()) {
    if (!(options.max_distance() >= 0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("max_distance must be at least 0, not ", options.max_distance()));
    }
    segments.max_distance = options.max_distance();
  }
  segments.filter = IndexFilterFromProto(options.filter());
  if (options.within_clip_id() != 0) segments.clip_id = options.within_clip_id();
  segments.cut_at_distance_jump = options.cut_at_distance_jump();
  return segments;
}

void ToProto(const engine::SegmentResult& result, v1::FindSegmentsResponse* proto) {
  proto->set_codebook_version(result.codebook_version);
  proto->set_query_seconds(result.query_seconds);
  proto->mutable_matches()->Reserve(static_cast<int>(result.matches.size()));
  for (const engine::FoundSegment& found : result.matches) {
    v1::SegmentMatch* match = proto->add_matches();
    match->set_clip_id(found.match.clip->clip_id);
    match->set_name(found.match.clip->name);
    match->set_label(found.match.clip->label);
    match->set_start_seconds(found.start_seconds);
    match->set_end_seconds(found.end_seconds);
    match->set_start_frame(found.first_frame);
    match->set_end_frame(found.last_frame);
    match->set_distance(found.match.distance);
  }
}

std::string PageTokenOf(std::int64_t after_id) {
  return after_id == 0 ? std::string() : absl::StrCat(after_id);
}

absl::StatusOr<std::int64_t> AfterIdOfPageToken(const std::string& token) {
  if (token.empty()) return 0;
  std::int64_t after_id = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), after_id);
  if (error != std::errc() || end != token.data() + token.size() || after_id <= 0) {
    return absl::InvalidArgumentError("page_token is not a token this server issued");
  }
  return after_id;
}

absl::StatusOr<engine::ClipFormat> ClipFormatFromProto(v1::ClipFormat format) {
  switch (format) {
    case v1::CLIP_FORMAT_UNSPECIFIED:
      return engine::ClipFormat::kStored;
    case v1::CLIP_FORMAT_AMC:
      return engine::ClipFormat::kAmc;
    case v1::CLIP_FORMAT_BVH:
      return engine::ClipFormat::kBvh;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("unknown clip format ", static_cast<int>(format)));
  }
}

v1::ClipFormat ClipFormatToProto(engine::ClipFormat format) {
  switch (format) {
    case engine::ClipFormat::kAmc:
      return v1::CLIP_FORMAT_AMC;
    case engine::ClipFormat::kBvh:
      return v1::CLIP_FORMAT_BVH;
    case engine::ClipFormat::kStored:
      break;
  }
  return v1::CLIP_FORMAT_UNSPECIFIED;
}

void ToProto(const StickFigures& figures, v1::StickFigures* proto) {
  for (const StickFigures::Joint& joint : figures.joints) {
    v1::PoseJoint* out = proto->add_joints();
    out->set_name(joint.name);
    out->set_parent(joint.parent);
    if (joint.part) {
      switch (*joint.part) {
        case BodyPart::kTorso:
          out->set_part(v1::BODY_PART_TORSO);
          break;
        case BodyPart::kArms:
          out->set_part(v1::BODY_PART_ARMS);
          break;
        case BodyPart::kLegs:
          out->set_part(v1::BODY_PART_LEGS);
          break;
        case BodyPart::kIgnored:
          break;
      }
    }
  }
  proto->set_up_axis(static_cast<uint32_t>(figures.up_axis));
  proto->set_up_negative(figures.up_sign < 0);
  const std::size_t joint_count = figures.joints.size();
  for (std::size_t f = 0; f < figures.frames.size(); ++f) {
    v1::Pose* pose = proto->add_poses();
    pose->set_frame(static_cast<uint32_t>(figures.frames[f]));
    pose->set_seconds(figures.fps > 0 ? figures.frames[f] / figures.fps : 0);
    for (std::size_t j = 0; j < joint_count; ++j) {
      const Eigen::Vector3d& position = figures.positions[f * joint_count + j];
      for (int axis = 0; axis < 3; ++axis) pose->add_positions(static_cast<float>(position[axis]));
    }
  }
}

}  // namespace motionq::server
