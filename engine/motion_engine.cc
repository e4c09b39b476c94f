#include "engine/motion_engine.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <system_error>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/asf_reader.h"
#include "core/bvh_writer.h"
#include "core/codebook_file.h"
#include "core/rig_mapping.h"
#include "core/stick_figures.h"
#include "core/window_features.h"
#include "engine/internal/segment_times.h"
#include "util/status.h"

namespace motionq::engine {
namespace {

using search::IndexedClipInfo;

constexpr std::size_t kMaxNameBytes = 256;
constexpr double kMaxFps = 10000;

absl::Status Annotate(const absl::Status& status, std::string_view context) {
  return absl::Status(status.code(), absl::StrCat(std::string(context), ": ", status.message()));
}

}  // namespace

absl::Status ValidateClipLabels(const ClipLabels& labels) {
  if (labels.name.empty()) return absl::InvalidArgumentError("clip name is required");
  if (labels.name.size() > kMaxNameBytes) {
    return absl::InvalidArgumentError(
        absl::StrCat("clip name is longer than ", kMaxNameBytes, " bytes"));
  }
  for (std::size_t i = 0; i < labels.tags.size(); ++i) {
    if (labels.tags[i].first.empty())
      return absl::InvalidArgumentError("tag keys must be non-empty");
    for (std::size_t j = 0; j < i; ++j) {
      if (labels.tags[j].first == labels.tags[i].first) {
        return absl::InvalidArgumentError("tag keys must be distinct");
      }
    }
  }
  return absl::OkStatus();
}

namespace {

IndexedClipInfo InfoOf(std::int64_t clip_id, storage::ClipMetadata metadata,
                       const Histogram& histogram, std::vector<FeaturePoint> normalised_features,
                       std::vector<Symbol> symbols) {
  IndexedClipInfo info{std::move(static_cast<ClipLabels&>(metadata)), clip_id, histogram,
                       std::move(normalised_features), std::move(symbols)};
  info.fps = metadata.fps;
  info.frame_count = metadata.frame_count;
  return info;
}

// An example as the index holds clips under `codebook`: its normalised features and its
// quantization, redone when the codebook switched while the example streamed in.
struct ExampleUnderCodebook {
  std::vector<FeaturePoint> normalised;
  QuantizedClip quantized;
};
ExampleUnderCodebook UnderCodebook(const AssembledClip& example, const ActiveCodebook& codebook) {
  return {search::ToFeaturePoints(codebook.codebook.Normalise(example.features)),
          codebook.version == example.codebook->version
              ? example.quantized
              : QuantizeFeatures(codebook.codebook, example.features)};
}

// `count` stick figures of `motion` (frames of `skeleton`), parts placed as the features place
// them.
absl::StatusOr<StickFigures> FiguresOf(const ResolvedSkeleton& skeleton, const Motion& motion,
                                       int count) {
  const std::vector<int> frames = EvenlySpacedFrames(motion.frame_count(), count);
  if (skeleton.format == ClipFormat::kBvh) {
    MOTIONQ_ASSIGN_OR_RETURN(const BodyPartMap map, MapBvhJoints(skeleton.bvh));
    return StickFiguresOf(skeleton.bvh, motion, map, frames);
  }
  return StickFiguresOf(skeleton.skeleton, motion, CmuBodyPartMap(), frames);
}

std::int64_t FileSizeOrZero(const std::string& path) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  return error ? 0 : static_cast<std::int64_t>(size);
}

}  // namespace

std::string ClipFormatName(ClipFormat format) {
  switch (format) {
    case ClipFormat::kAmc:
      return "AMC";
    case ClipFormat::kBvh:
      return "BVH";
    case ClipFormat::kStored:
      break;
  }
  return "stored";
}

std::string ResolvedSkeleton::name() const {
  return format == ClipFormat::kBvh ? bvh.joints.front().name : skeleton.name;
}

int ResolvedSkeleton::channel_count() const {
  return format == ClipFormat::kBvh ? bvh.channel_count() : skeleton.channel_count();
}

std::string ChannelLayoutOf(const BvhSkeleton& skeleton) {
  std::string layout;
  for (const BvhJoint& joint : skeleton.joints) {
    if (joint.channels.empty()) continue;
    if (!layout.empty()) layout += ';';
    absl::StrAppend(&layout, joint.name, ":");
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      absl::StrAppend(&layout, c == 0 ? "" : ",", std::string(BvhChannelName(joint.channels[c])));
    }
  }
  return layout;
}

ClipFormat SkeletonFormatOf(std::string_view stored_text) {
  return stored_text.starts_with("HIERARCHY\n") ? ClipFormat::kBvh : ClipFormat::kAmc;
}

absl::StatusOr<std::shared_ptr<const ResolvedSkeleton>> ResolveBvhSkeleton(BvhSkeleton skeleton) {
  MOTIONQ_ASSIGN_OR_RETURN(const BodyPartMap map, MapBvhJoints(skeleton));
  MOTIONQ_ASSIGN_OR_RETURN(FeatureLayout layout, FeatureLayoutOf(skeleton, map));
  auto resolved = std::make_shared<ResolvedSkeleton>();
  resolved->format = ClipFormat::kBvh;
  resolved->text = WriteBvhHierarchy(skeleton);
  resolved->bvh = std::move(skeleton);
  resolved->layout = std::move(layout);
  return resolved;
}

std::string ChannelLayoutOf(const Skeleton& skeleton) {
  std::string layout;
  for (std::size_t s = 0; s < skeleton.segments.size(); ++s) {
    const Segment& segment = skeleton.segments[s];
    if (segment.dofs.empty()) continue;
    if (!layout.empty()) layout += ';';
    absl::StrAppend(&layout, segment.name, ":");
    for (std::size_t d = 0; d < segment.dofs.size(); ++d) {
      absl::StrAppend(&layout, d == 0 ? "" : ",", std::string(DofName(segment.dofs[d])));
    }
  }
  return layout;
}

// ---------------------------------------------------------------------------------------------
// ClipAssembler

namespace {

std::variant<AmcReader, BvhReader> ReaderFor(const ResolvedSkeleton* skeleton,
                                             const std::string& name, double fps,
                                             std::size_t max_bytes) {
  // One byte over the limit is the reader's to see, so that Feed's own check answers first.
  if (skeleton == nullptr) {
    return BvhReader(BvhReaderOptions{.source_name = name, .max_bytes = max_bytes + 1});
  }
  return AmcReader(skeleton->skeleton,
                   AmcReaderOptions{.source_name = name, .fps = fps, .max_bytes = max_bytes + 1});
}

}  // namespace

ClipAssembler::ClipAssembler(std::shared_ptr<const ResolvedSkeleton> skeleton,
                             std::shared_ptr<const ActiveCodebook> codebook, std::string name,
                             double fps, std::size_t max_bytes,
                             std::unique_ptr<internal::AmcEncodingThread> encoding)
    : skeleton_(std::move(skeleton)),
      codebook_(std::move(codebook)),
      name_(std::move(name)),
      fps_(fps),
      max_bytes_(max_bytes),
      encoding_(std::move(encoding)),
      reader_(ReaderFor(skeleton_.get(), name_, fps, max_bytes)) {}

absl::Status ClipAssembler::Feed(std::string chunk) {
  if (!status_.ok()) return status_;
  bytes_ += chunk.size();
  if (bytes_ > max_bytes_) {
    status_ = absl::ResourceExhaustedError(
        absl::StrCat(name_, ": the upload exceeds the server's limit of ", max_bytes_, " bytes"));
    return status_;
  }
  auto shared = std::make_shared<const std::string>(std::move(chunk));
  if (encoding_ != nullptr) encoding_->Append(shared);
  status_ = std::visit([&shared](auto& reader) { return reader.Feed(*shared); }, reader_);
  return status_;
}

absl::StatusOr<Motion> ClipAssembler::FinishMotion() {
  if (AmcReader* amc = std::get_if<AmcReader>(&reader_)) return amc->Finish();
  MOTIONQ_ASSIGN_OR_RETURN(BvhClip clip, std::get<BvhReader>(reader_).Finish());
  auto skeleton = ResolveBvhSkeleton(std::move(clip.skeleton));
  if (!skeleton.ok()) return Annotate(skeleton.status(), name_);
  skeleton_ = *std::move(skeleton);
  fps_ = clip.motion.fps;
  return std::move(clip.motion);
}

absl::StatusOr<AssembledClip> ClipAssembler::Finish() {
  if (!status_.ok()) return status_;
  MOTIONQ_ASSIGN_OR_RETURN(Motion motion, FinishMotion());
  auto features = ExtractFeatures(motion, skeleton_->layout, codebook_->codebook.features());
  if (!features.ok()) return Annotate(features.status(), name_);
  AssembledClip clip;
  clip.skeleton = skeleton_;
  clip.codebook = codebook_;
  clip.fps = fps_;
  clip.frame_count = motion.frame_count();
  clip.quantized = QuantizeFeatures(codebook_->codebook, *features);
  clip.features = *std::move(features);
  if (encoding_ != nullptr) {
    MOTIONQ_ASSIGN_OR_RETURN(clip.amc, encoding_->Finish());
  } else {
    clip.motion = std::move(motion);
  }
  return clip;
}

// ---------------------------------------------------------------------------------------------
// MotionEngine: set-up

MotionEngine::MotionEngine(EngineOptions options, std::unique_ptr<storage::MotionStore> store)
    : options_(std::move(options)), store_(std::move(store)) {}

MotionEngine::~MotionEngine() = default;

absl::StatusOr<std::unique_ptr<MotionEngine>> MotionEngine::Open(const EngineOptions& options) {
  storage::StoreOptions store_options;
  store_options.retain_raw_amc = options.retain_raw_amc;
  auto store = storage::MotionStore::Open(options.db_path, store_options);
  if (!store.ok()) return Annotate(store.status(), options.db_path);
  std::unique_ptr<MotionEngine> engine(new MotionEngine(options, *std::move(store)));
  MOTIONQ_RETURN_IF_ERROR(engine->InstallDefaultCodebookIfNeeded());
  return engine;
}

absl::Status MotionEngine::InstallDefaultCodebookIfNeeded() {
  std::lock_guard lock(write_mutex_);
  auto active = store_->GetActiveCodebook();
  if (active.ok()) {
    auto codebook = CodebookFromBytes(active->serialized);
    if (!codebook.ok()) {
      return absl::DataLossError(absl::StrCat("active codebook version ", active->version,
                                              " is unreadable: ", codebook.status().message()));
    }
    {
      std::lock_guard codebook_lock(codebook_mutex_);
      codebook_ = std::make_shared<const ActiveCodebook>(
          ActiveCodebook{active->version, *std::move(codebook)});
    }
    return ReloadIndexLocked();
  }
  if (!absl::IsNotFound(active.status())) return active.status();

  auto codebook = ReadCodebookFile(options_.default_codebook_path);
  if (!codebook.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat("the database has no codebook and the default one cannot be read: ",
                     codebook.status().message()));
  }
  MOTIONQ_ASSIGN_OR_RETURN(const std::int64_t version,
                           store_->AddCodebook(CodebookToBytes(*codebook)));
  int requantized = 0;
  return ActivateLocked(version, *codebook, &requantized);
}

absl::Status MotionEngine::ActivateLocked(std::int64_t version, const Codebook& codebook,
                                          int* requantized_count) {
  std::map<std::int64_t, storage::Quantization> quantizations;
  MOTIONQ_RETURN_IF_ERROR(
      store_->ForEachFeatures([&](std::int64_t clip_id, const FeatureMatrix& features) {
        QuantizedClip quantized = QuantizeFeatures(codebook, features);
        quantizations.emplace_hint(
            quantizations.end(), clip_id,
            storage::Quantization{std::move(quantized.runs), quantized.histogram});
        return absl::OkStatus();
      }));
  MOTIONQ_RETURN_IF_ERROR(store_->ActivateCodebook(version, quantizations));
  {
    std::lock_guard codebook_lock(codebook_mutex_);
    codebook_ = std::make_shared<const ActiveCodebook>(ActiveCodebook{version, codebook});
  }
  *requantized_count = static_cast<int>(quantizations.size());
  return ReloadIndexLocked();
}

absl::Status MotionEngine::ReloadIndex() {
  std::lock_guard lock(write_mutex_);
  return ReloadIndexLocked();
}

absl::Status MotionEngine::ReloadIndexLocked() {
  const std::shared_ptr<const ActiveCodebook> codebook = this->codebook();
  // The clips' records and their features are read at once, on two reader connections; both
  // come in ascending id order.
  std::vector<std::pair<std::int64_t, std::vector<FeaturePoint>>> features;
  absl::Status features_read;
  std::thread feature_reader([&] {
    features_read =
        store_->ForEachFeatures([&](std::int64_t clip_id, const FeatureMatrix& clip_features) {
          features.emplace_back(
              clip_id, search::ToFeaturePoints(codebook->codebook.Normalise(clip_features)));
          return absl::OkStatus();
        });
  });
  absl::StatusOr<storage::ActiveIndex> active = store_->LoadActiveIndex();
  feature_reader.join();
  MOTIONQ_RETURN_IF_ERROR(active.status());
  MOTIONQ_RETURN_IF_ERROR(features_read);
  std::vector<IndexedClipInfo> clips;
  clips.reserve(active->clips.size());
  auto next_features = features.begin();
  for (storage::IndexedClip& indexed : active->clips) {
    while (next_features != features.end() && next_features->first < indexed.clip.id) {
      ++next_features;
    }
    std::vector<FeaturePoint> clip_features;
    if (next_features != features.end() && next_features->first == indexed.clip.id) {
      clip_features = std::move(next_features->second);
    }
    clips.push_back(InfoOf(indexed.clip.id, std::move(indexed.clip.metadata),
                           indexed.quantization.histogram, std::move(clip_features),
                           RunLengthDecode(indexed.quantization.runs)));
  }
  index_.Reset(active->codebook_version, std::move(clips));
  return absl::OkStatus();
}

std::shared_ptr<const ActiveCodebook> MotionEngine::codebook() const {
  std::lock_guard lock(codebook_mutex_);
  return codebook_;
}

// ---------------------------------------------------------------------------------------------
// Skeletons

namespace {

absl::StatusOr<std::shared_ptr<ResolvedSkeleton>> ResolveAsf(std::string_view asf_text) {
  auto skeleton = ParseAsf(asf_text, AsfReaderOptions{.source_name = "skeleton"});
  if (!skeleton.ok()) return skeleton.status();
  auto layout = FeatureLayoutOf(*skeleton);
  if (!layout.ok()) return Annotate(layout.status(), "skeleton");
  auto resolved = std::make_shared<ResolvedSkeleton>();
  resolved->text = std::string(asf_text);
  resolved->skeleton = *std::move(skeleton);
  resolved->layout = *std::move(layout);
  return resolved;
}

absl::StatusOr<std::shared_ptr<const ResolvedSkeleton>> ResolveStored(std::string_view text,
                                                                      std::int64_t id) {
  std::shared_ptr<ResolvedSkeleton> resolved;
  if (SkeletonFormatOf(text) == ClipFormat::kBvh) {
    auto skeleton = ParseBvhHierarchy(text, BvhReaderOptions{.source_name = "skeleton"});
    if (!skeleton.ok()) return skeleton.status();
    MOTIONQ_ASSIGN_OR_RETURN(auto bvh, ResolveBvhSkeleton(*std::move(skeleton)));
    resolved = std::make_shared<ResolvedSkeleton>(*bvh);
  } else {
    MOTIONQ_ASSIGN_OR_RETURN(resolved, ResolveAsf(text));
  }
  resolved->id = id;
  return resolved;
}

}  // namespace

absl::StatusOr<std::shared_ptr<const ResolvedSkeleton>> MotionEngine::ParseSkeleton(
    std::string_view asf_text) {
  if (asf_text.empty()) return absl::InvalidArgumentError("skeleton: the ASF text is empty");
  return ResolveAsf(asf_text);
}

absl::StatusOr<SkeletonRegistration> MotionEngine::RegisterSkeleton(std::string_view asf_text) {
  MOTIONQ_ASSIGN_OR_RETURN(auto parsed, ParseSkeleton(asf_text));
  std::lock_guard lock(write_mutex_);
  MOTIONQ_ASSIGN_OR_RETURN(const auto put,
                           store_->PutSkeleton({parsed->skeleton.name, parsed->text,
                                                ChannelLayoutOf(parsed->skeleton)}));
  auto stored = std::make_shared<ResolvedSkeleton>(*parsed);
  stored->id = put.id;
  {
    std::lock_guard cache_lock(skeleton_mutex_);
    skeletons_[put.id] = stored;
  }
  return SkeletonRegistration{put.id, !put.already_existed, stored->skeleton.name,
                              stored->skeleton.channel_count()};
}

absl::StatusOr<std::shared_ptr<const ResolvedSkeleton>> MotionEngine::SkeletonById(
    std::int64_t id) {
  {
    std::lock_guard lock(skeleton_mutex_);
    if (auto it = skeletons_.find(id); it != skeletons_.end()) return it->second;
  }
  auto record = store_->GetSkeleton(id);
  if (absl::IsNotFound(record.status())) {
    return absl::FailedPreconditionError(
        absl::StrCat("unknown skeleton id ", id, ": register the skeleton first"));
  }
  if (!record.ok()) return record.status();
  MOTIONQ_ASSIGN_OR_RETURN(auto resolved, ResolveStored(record->asf_text, id));
  std::lock_guard lock(skeleton_mutex_);
  return skeletons_.try_emplace(id, std::move(resolved)).first->second;
}

// ---------------------------------------------------------------------------------------------
// Clips

absl::StatusOr<ClipAssembler> MotionEngine::StartClip(
    std::shared_ptr<const ResolvedSkeleton> skeleton, std::string name, double fps,
    bool for_storage) {
  if (skeleton->format != ClipFormat::kAmc) {
    return absl::InvalidArgumentError(
        absl::StrCat("skeleton ", skeleton->id,
                     " is a BVH clip's skeleton: upload or search BVH clips as BVH files"));
  }
  if (fps == 0) fps = kDefaultFps;
  if (!std::isfinite(fps) || fps < 0 || fps > kMaxFps) {
    return absl::InvalidArgumentError(
        absl::StrCat("fps must be a positive number of frames per second (at most ", kMaxFps, ")"));
  }
  if (name.empty()) name = "clip";
  std::unique_ptr<internal::AmcEncodingThread> encoding;
  if (for_storage) {
    MOTIONQ_ASSIGN_OR_RETURN(storage::RawAmcEncoder encoder, store_->NewAmcEncoder());
    encoding = std::make_unique<internal::AmcEncodingThread>(std::move(encoder));
  }
  return ClipAssembler(std::move(skeleton), codebook(), std::move(name), fps,
                       options_.max_upload_bytes, std::move(encoding));
}

absl::StatusOr<ClipAssembler> MotionEngine::StartBvhClip(std::string name, bool for_storage) {
  if (name.empty()) name = "clip";
  std::unique_ptr<internal::AmcEncodingThread> encoding;
  if (for_storage) {
    MOTIONQ_ASSIGN_OR_RETURN(storage::RawAmcEncoder encoder, store_->NewAmcEncoder());
    encoding = std::make_unique<internal::AmcEncodingThread>(std::move(encoder));
  }
  return ClipAssembler(nullptr, codebook(), std::move(name), 0, options_.max_upload_bytes,
                       std::move(encoding));
}

absl::StatusOr<StoredClip> MotionEngine::StoreClip(AssembledClip clip, ClipLabels labels) {
  MOTIONQ_RETURN_IF_ERROR(ValidateClipLabels(labels));
  std::sort(labels.tags.begin(), labels.tags.end());

  std::lock_guard lock(write_mutex_);
  std::int64_t skeleton_id = clip.skeleton->id;
  if (skeleton_id == 0) {
    const ResolvedSkeleton& skeleton = *clip.skeleton;
    MOTIONQ_ASSIGN_OR_RETURN(const auto put,
                             store_->PutSkeleton({skeleton.name(), skeleton.text,
                                                  skeleton.format == ClipFormat::kBvh
                                                      ? ChannelLayoutOf(skeleton.bvh)
                                                      : ChannelLayoutOf(skeleton.skeleton)}));
    skeleton_id = put.id;
  }
  // The codebook may have been switched since the clip was featurised; the feature
  // configuration never changes within a database, so re-quantizing is enough.
  const std::shared_ptr<const ActiveCodebook> codebook = this->codebook();
  if (codebook->version != clip.codebook->version) {
    clip.quantized = QuantizeFeatures(codebook->codebook, clip.features);
  }
  const FeatureConfig& features = codebook->codebook.features();

  storage::NewClip new_clip;
  new_clip.metadata = {std::move(labels), clip.fps, clip.frame_count, skeleton_id};
  new_clip.amc = std::move(clip.amc);
  new_clip.features = std::move(clip.features);
  new_clip.window_seconds = features.window_seconds;
  new_clip.stride_seconds = features.stride_seconds;
  new_clip.codebook_version = codebook->version;
  new_clip.quantization = storage::Quantization{clip.quantized.runs, clip.quantized.histogram};
  MOTIONQ_ASSIGN_OR_RETURN(const auto put, store_->PutClip(new_clip));
  ingested_uploads_.fetch_add(1, std::memory_order_relaxed);
  ingested_bytes_.fetch_add(new_clip.amc.size, std::memory_order_relaxed);
  ingested_frames_.fetch_add(clip.frame_count, std::memory_order_relaxed);

  StoredClip stored;
  stored.clip_id = put.id;
  stored.created = !put.already_existed;
  stored.skeleton_id = skeleton_id;
  stored.codebook_version = codebook->version;
  stored.frame_count = clip.frame_count;
  stored.fps = clip.fps;
  if (put.already_existed) {
    // Same bytes, skeleton and name: report what is stored (its own labels may differ).
    MOTIONQ_ASSIGN_OR_RETURN(storage::Quantization existing,
                             store_->GetQuantization(put.id, codebook->version));
    stored.runs = std::move(existing.runs);
    stored.histogram = existing.histogram;
    return stored;
  }
  index_.Upsert(InfoOf(put.id, std::move(new_clip.metadata), clip.quantized.histogram,
                       search::ToFeaturePoints(codebook->codebook.Normalise(new_clip.features)),
                       clip.quantized.symbols));
  stored.runs = std::move(clip.quantized.runs);
  stored.histogram = clip.quantized.histogram;
  return stored;
}

absl::StatusOr<ClipDetails> MotionEngine::GetClip(std::int64_t clip_id, bool with_runs) {
  auto record = store_->GetClip(clip_id);
  if (absl::IsNotFound(record.status())) {
    return absl::NotFoundError(absl::StrCat("clip ", clip_id, " not found"));
  }
  if (!record.ok()) return record.status();
  const std::int64_t version = codebook()->version;
  ClipDetails details;
  MOTIONQ_ASSIGN_OR_RETURN(details.format, FormatOf(*record));
  details.record = *std::move(record);
  details.codebook_version = version;
  auto indexed = index_.Find(clip_id);
  if (!with_runs && indexed && index_.codebook_version() == version) {
    details.histogram = indexed->histogram;
    return details;
  }
  MOTIONQ_ASSIGN_OR_RETURN(storage::Quantization quantization,
                           store_->GetQuantization(clip_id, version));
  details.histogram = quantization.histogram;
  if (with_runs) details.runs = std::move(quantization.runs);
  return details;
}

absl::StatusOr<ClipListing> MotionEngine::ListClips(const storage::ClipFilter& filter,
                                                    std::int64_t after_id, int limit) {
  MOTIONQ_ASSIGN_OR_RETURN(storage::ClipPage page, store_->ListClips(filter, after_id, limit));
  const std::int64_t version = codebook()->version;
  ClipListing listing;
  listing.next_after_id = page.next_cursor;
  listing.clips.reserve(page.clips.size());
  for (storage::ClipRecord& record : page.clips) {
    ClipDetails details;
    details.codebook_version = version;
    MOTIONQ_ASSIGN_OR_RETURN(details.format, FormatOf(record));
    if (auto indexed = index_.Find(record.id)) {
      details.histogram = indexed->histogram;
    } else {
      // Stored after the index was read, or deleted meanwhile: ask storage.
      auto quantization = store_->GetQuantization(record.id, version);
      if (absl::IsNotFound(quantization.status())) continue;
      if (!quantization.ok()) return quantization.status();
      details.histogram = quantization->histogram;
    }
    details.record = std::move(record);
    listing.clips.push_back(std::move(details));
  }
  return listing;
}

absl::StatusOr<ClipFormat> MotionEngine::FormatOf(const storage::ClipRecord& record) {
  MOTIONQ_ASSIGN_OR_RETURN(auto skeleton, SkeletonById(record.metadata.skeleton_id));
  return skeleton->format;
}

absl::Status MotionEngine::DeleteClip(std::int64_t clip_id) {
  std::lock_guard lock(write_mutex_);
  const absl::Status status = store_->DeleteClip(clip_id);
  if (absl::IsNotFound(status)) {
    return absl::NotFoundError(absl::StrCat("clip ", clip_id, " not found"));
  }
  MOTIONQ_RETURN_IF_ERROR(status);
  index_.Remove(clip_id);
  return absl::OkStatus();
}

// ---------------------------------------------------------------------------------------------
// Search

absl::StatusOr<SearchResult> MotionEngine::SearchById(std::int64_t clip_id,
                                                      const SearchParams& params) {
  const std::shared_ptr<const IndexedClipInfo> query = index_.Find(clip_id);
  if (!query) return absl::NotFoundError(absl::StrCat("clip ", clip_id, " not found"));
  std::optional<std::int64_t> exclude;
  if (!params.include_self) exclude = clip_id;
  // The query runs are reported for examples only; a stored clip has GetClip.
  return Search({query->histogram, query->features, query->symbols}, exclude, params,
                index_.codebook_version());
}

absl::StatusOr<SearchResult> MotionEngine::SearchByExample(const AssembledClip& example,
                                                           const SearchParams& params) {
  std::shared_ptr<const ActiveCodebook> codebook = this->codebook();
  const auto [normalised, quantized] = UnderCodebook(example, *codebook);
  MOTIONQ_ASSIGN_OR_RETURN(SearchResult result,
                           Search({quantized.histogram, normalised, quantized.symbols},
                                  std::nullopt, params, codebook->version));
  result.query_runs = quantized.runs;
  if (params.query_poses > 0) {
    MOTIONQ_ASSIGN_OR_RETURN(result.query_poses,
                             FiguresOf(*example.skeleton, example.motion, params.query_poses));
  }
  return result;
}

absl::StatusOr<SearchResult> MotionEngine::Search(const search::SearchQuery& query,
                                                  std::optional<std::int64_t> exclude,
                                                  const SearchParams& params,
                                                  std::int64_t codebook_version) {
  search::SearchOptions options = params.options;
  options.exclude = exclude;
  SearchResult result;
  result.codebook_version = codebook_version;
  result.query_histogram = query.histogram;
  MOTIONQ_ASSIGN_OR_RETURN(result.hits, index_.Search(query, options));
  return result;
}

absl::StatusOr<SegmentResult> MotionEngine::FindSegments(
    std::int64_t clip_id, const SegmentQueryRange& range,
    const search::SegmentSearchOptions& options) {
  const std::shared_ptr<const IndexedClipInfo> query = index_.Find(clip_id);
  if (!query) return absl::NotFoundError(absl::StrCat("clip ", clip_id, " not found"));
  const std::shared_ptr<const ActiveCodebook> codebook = this->codebook();
  MOTIONQ_ASSIGN_OR_RETURN(
      const internal::ClipTiming timing,
      internal::TimingOf(query->fps, query->frame_count, codebook->codebook.features()));
  const int windows = static_cast<int>(std::max(query->features.size(), query->symbols.size()));
  MOTIONQ_ASSIGN_OR_RETURN(
      const internal::WindowRange part,
      internal::WindowsInRange(timing, windows, range.from_seconds, range.to_seconds, clip_id));
  const auto part_of = [&part](const auto& sequence) {
    using Point = typename std::decay_t<decltype(sequence)>::value_type;
    if (sequence.empty()) return std::span<const Point>();
    return std::span<const Point>(sequence).subspan(part.first, part.last - part.first + 1);
  };
  search::SearchQuery search_query;
  search_query.features = part_of(query->features);
  search_query.symbols = part_of(query->symbols);
  MOTIONQ_ASSIGN_OR_RETURN(SegmentResult result, Segments(search_query, options, *codebook));
  const internal::FrameRange frames = internal::FramesOfWindows(timing, part.first, part.last);
  result.query_seconds = frames.end_seconds - frames.start_seconds;
  return result;
}

absl::StatusOr<SegmentResult> MotionEngine::FindSegmentsByExample(
    const AssembledClip& example, const search::SegmentSearchOptions& options) {
  const std::shared_ptr<const ActiveCodebook> codebook = this->codebook();
  const auto [normalised, quantized] = UnderCodebook(example, *codebook);
  MOTIONQ_ASSIGN_OR_RETURN(
      SegmentResult result,
      Segments({quantized.histogram, normalised, quantized.symbols}, options, *codebook));
  MOTIONQ_ASSIGN_OR_RETURN(
      const internal::ClipTiming timing,
      internal::TimingOf(example.fps, example.frame_count, example.codebook->codebook.features()));
  const internal::FrameRange frames =
      internal::FramesOfWindows(timing, 0, static_cast<int>(example.features.rows()) - 1);
  result.query_seconds = frames.end_seconds - frames.start_seconds;
  return result;
}

absl::StatusOr<SegmentResult> MotionEngine::Segments(const search::SearchQuery& query,
                                                     const search::SegmentSearchOptions& options,
                                                     const ActiveCodebook& codebook) {
  if (options.clip_id && !index_.Find(*options.clip_id)) {
    return absl::NotFoundError(absl::StrCat("clip ", *options.clip_id, " not found"));
  }
  SegmentResult result;
  result.codebook_version = index_.codebook_version();
  MOTIONQ_ASSIGN_OR_RETURN(std::vector<search::SegmentMatch> matches,
                           index_.FindSegments(query, options));
  result.matches.reserve(matches.size());
  for (search::SegmentMatch& match : matches) {
    MOTIONQ_ASSIGN_OR_RETURN(
        const internal::ClipTiming timing,
        internal::TimingOf(match.clip->fps, match.clip->frame_count, codebook.codebook.features()));
    const internal::FrameRange frames =
        internal::FramesOfWindows(timing, match.first_window, match.last_window);
    result.matches.push_back({std::move(match), frames.first_frame, frames.last_frame,
                              frames.start_seconds, frames.end_seconds});
  }
  return result;
}

// ---------------------------------------------------------------------------------------------
// Admin

absl::StatusOr<TrainResult> MotionEngine::TrainCodebook(const TrainParams& params) {
  const std::shared_ptr<const ActiveCodebook> current = codebook();
  std::vector<FeatureMatrix> training;
  const bool everything =
      !params.filter.label && !params.filter.subject && params.filter.tags.empty();
  if (everything) {
    MOTIONQ_RETURN_IF_ERROR(
        store_->ForEachFeatures([&training](std::int64_t, const FeatureMatrix& features) {
          training.push_back(features);
          return absl::OkStatus();
        }));
  } else {
    std::int64_t after_id = 0;
    do {
      MOTIONQ_ASSIGN_OR_RETURN(storage::ClipPage page,
                               store_->ListClips(params.filter, after_id, 1000));
      for (const storage::ClipRecord& record : page.clips) {
        auto features = store_->GetFeatures(record.id);
        if (absl::IsNotFound(features.status())) continue;
        if (!features.ok()) return features.status();
        training.push_back(*std::move(features));
      }
      after_id = page.next_cursor;
    } while (after_id != 0);
  }
  if (training.empty()) {
    return absl::FailedPreconditionError("no stored clip matches the training filter");
  }

  TrainingOptions options;
  options.features = current->codebook.features();
  options.normalisation = current->codebook.normalisation().kind;
  options.covariance = current->codebook.covariance();
  if (params.seed != 0) options.seed = params.seed;
  if (params.restarts > 0) options.restarts = params.restarts;
  if (params.max_iterations > 0) options.em_iterations = params.max_iterations;
  auto trained = Codebook::Train(training, options);
  if (absl::IsInvalidArgument(trained.status())) {
    return absl::FailedPreconditionError(absl::StrCat(
        "cannot train a codebook on the selected clips: ", trained.status().message()));
  }
  if (!trained.ok()) return trained.status();

  TrainResult result;
  result.training_clip_count = static_cast<int>(training.size());
  for (const FeatureMatrix& features : training) result.training_window_count += features.rows();
  result.log_likelihood = trained->summary().log_likelihood;

  std::lock_guard lock(write_mutex_);
  MOTIONQ_ASSIGN_OR_RETURN(result.codebook_version, store_->AddCodebook(CodebookToBytes(*trained)));
  MOTIONQ_RETURN_IF_ERROR(
      ActivateLocked(result.codebook_version, *trained, &result.requantized_clip_count));
  return result;
}

absl::StatusOr<EngineStats> MotionEngine::GetStats() {
  EngineStats stats;
  MOTIONQ_ASSIGN_OR_RETURN(stats.store, store_->GetStats());
  stats.database_bytes = database_bytes();
  stats.codebook = codebook();
  return stats;
}

// ---------------------------------------------------------------------------------------------
// Operations

absl::StatusOr<storage::SkeletonRecord> MotionEngine::GetSkeleton(std::int64_t skeleton_id) {
  return store_->GetSkeleton(skeleton_id);
}

absl::StatusOr<ClipExport> MotionEngine::ExportClip(std::int64_t clip_id, ClipFormat format) {
  MOTIONQ_ASSIGN_OR_RETURN(ClipDetails clip, GetClip(clip_id, /*with_runs=*/false));
  if (format == ClipFormat::kStored) format = clip.format;
  if (format != clip.format && !(clip.format == ClipFormat::kAmc && format == ClipFormat::kBvh)) {
    return absl::InvalidArgumentError(
        absl::StrCat("clip ", clip_id, " is a ", ClipFormatName(clip.format),
                     " clip and cannot be exported as ", ClipFormatName(format)));
  }
  MOTIONQ_ASSIGN_OR_RETURN(storage::RawAmcReader bytes, OpenStoredBytes(clip));
  if (format == clip.format)
    return ClipExport{std::move(clip), format, ExportBytes(std::move(bytes))};
  MOTIONQ_ASSIGN_OR_RETURN(std::string bvh, AmcAsBvh(clip.record, bytes));
  MOTIONQ_ASSIGN_OR_RETURN(const storage::EncodedAmc hashed,
                           storage::EncodeAmc(bvh, /*compress=*/false));
  return ClipExport{std::move(clip), format, ExportBytes(std::move(bvh), hashed.content_hash)};
}

absl::StatusOr<std::string> MotionEngine::AmcAsBvh(const storage::ClipRecord& record,
                                                   storage::RawAmcReader& amc) {
  MOTIONQ_ASSIGN_OR_RETURN(auto skeleton, SkeletonById(record.metadata.skeleton_id));
  MOTIONQ_ASSIGN_OR_RETURN(const std::string text, amc.ReadAll());
  MOTIONQ_ASSIGN_OR_RETURN(
      const Motion motion,
      ParseAmc(text, skeleton->skeleton,
               AmcReaderOptions{.source_name = record.metadata.name, .fps = record.metadata.fps}));
  MOTIONQ_ASSIGN_OR_RETURN(const BvhClip bvh, BvhOfAcclaim(skeleton->skeleton, motion));
  return WriteBvh(bvh.skeleton, bvh.motion);
}

absl::StatusOr<storage::RawAmcReader> MotionEngine::OpenStoredBytes(const ClipDetails& clip) {
  const std::int64_t clip_id = clip.record.id;
  if (!clip.record.has_raw_amc) {
    return absl::FailedPreconditionError(absl::StrCat(
        "clip ", clip_id, " was stored without its bytes (the server ran with --retain-raw off)"));
  }
  auto bytes = store_->OpenRawAmc(clip_id);
  if (absl::IsNotFound(bytes.status())) {
    return absl::NotFoundError(absl::StrCat("clip ", clip_id, " not found"));
  }
  return bytes;
}

absl::StatusOr<StickFigures> MotionEngine::GetPoses(std::int64_t clip_id, int count) {
  if (count < 1 || count > kMaxPoses) {
    return absl::InvalidArgumentError(
        absl::StrCat("count must be 1..", kMaxPoses, " poses, got ", count));
  }
  MOTIONQ_ASSIGN_OR_RETURN(const ClipDetails clip, GetClip(clip_id, /*with_runs=*/false));
  MOTIONQ_ASSIGN_OR_RETURN(storage::RawAmcReader bytes, OpenStoredBytes(clip));
  MOTIONQ_ASSIGN_OR_RETURN(const std::string text, bytes.ReadAll());
  const std::string& name = clip.record.metadata.name;
  MOTIONQ_ASSIGN_OR_RETURN(auto skeleton, SkeletonById(clip.record.metadata.skeleton_id));
  if (skeleton->format == ClipFormat::kBvh) {
    MOTIONQ_ASSIGN_OR_RETURN(const BvhClip bvh, ParseBvh(text, {.source_name = name}));
    return FiguresOf(*skeleton, bvh.motion, count);
  }
  MOTIONQ_ASSIGN_OR_RETURN(
      const Motion motion,
      ParseAmc(text, skeleton->skeleton,
               AmcReaderOptions{.source_name = name, .fps = clip.record.metadata.fps}));
  return FiguresOf(*skeleton, motion, count);
}

ExportBytes::ExportBytes(storage::RawAmcReader stored)
    : stored_(std::move(stored)), content_hash_(stored_->content_hash()) {}

ExportBytes::ExportBytes(std::string converted, std::string content_hash)
    : converted_(std::move(converted)), content_hash_(std::move(content_hash)) {}

std::int64_t ExportBytes::size() const {
  return stored_ ? stored_->size() : static_cast<std::int64_t>(converted_.size());
}

const std::string& ExportBytes::content_hash() const { return content_hash_; }

absl::StatusOr<std::size_t> ExportBytes::Read(char* out, std::size_t capacity) {
  if (stored_) return stored_->Read(out, capacity);
  const std::size_t count = std::min(capacity, converted_.size() - read_);
  std::copy_n(converted_.data() + read_, count, out);
  read_ += count;
  return count;
}

absl::StatusOr<std::unique_ptr<storage::DatabaseSnapshot>> MotionEngine::Backup(
    const std::function<absl::Status()>& keep_going) {
  return store_->Snapshot(keep_going);
}

IngestCounts MotionEngine::ingest_counts() const {
  return {ingested_uploads_.load(std::memory_order_relaxed),
          ingested_bytes_.load(std::memory_order_relaxed),
          ingested_frames_.load(std::memory_order_relaxed)};
}

std::int64_t MotionEngine::database_bytes() const {
  return FileSizeOrZero(options_.db_path) + FileSizeOrZero(options_.db_path + "-wal");
}

}  // namespace motionq::engine
