// MotionEngine: what the gRPC services do, without gRPC. It owns the motion database
// (storage::MotionStore), the active codebook, the in-memory histogram index and a cache of
// parsed skeletons, and keeps the three consistent.
//
// Ingest is two-phase so that a rejected upload changes nothing: ClipAssembler parses and
// featurises the whole clip in memory first (any error is returned before storage is touched),
// then StoreClip quantizes it and writes it in one storage transaction and updates the index
// after the commit. Writes (StoreClip, DeleteClip, RegisterSkeleton, codebook switches) are
// serialised by one writer mutex held across "database write + index update", so the index
// changes in the same order as the database. Reads (searches, GetClip, ListClips, GetStats,
// ExportClip, Backup) take no writer lock and run concurrently with everything.
//
// Clips come as ASF/AMC (a skeleton registered or given with the clip, then the AMC text) or as
// BVH (the file holds its skeleton: its joints are placed in body parts by name,
// core/rig_mapping.h, and the HIERARCHY section is stored as the clip's skeleton, so clips of
// one rig share it). A clip's format is its skeleton's.
//
// Error codes: INVALID_ARGUMENT (bad skeleton, clip or request; the reader's "<name>:<line>:
// reason" message is kept), FAILED_PRECONDITION (unknown skeleton id; too little data to train),
// NOT_FOUND (unknown clip), RESOURCE_EXHAUSTED (upload over the byte limit), and the storage
// layer's codes for database trouble.
//
// Thread safety: every public method may be called from any number of threads.
#ifndef MOTIONQ_ENGINE_MOTION_ENGINE_H_
#define MOTIONQ_ENGINE_MOTION_ENGINE_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <variant>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/amc_reader.h"
#include "core/body_parts.h"
#include "core/bvh_reader.h"
#include "core/bvh_skeleton.h"
#include "core/codebook.h"
#include "core/feature_layout.h"
#include "core/histogram_distance.h"
#include "core/quantization.h"
#include "core/skeleton.h"
#include "core/stick_figures.h"
#include "engine/internal/amc_encoding_thread.h"
#include "search/clip_index.h"
#include "search/query.h"
#include "search/subsequence_search.h"
#include "storage/database_snapshot.h"
#include "storage/motion_store.h"
#include "storage/raw_amc_reader.h"

namespace motionq::engine {

struct EngineOptions {
  std::string db_path;
  // Codebook installed as version 1 (and made active) when the database has no active one.
  std::string default_codebook_path;
  bool retain_raw_amc = true;
  // Largest clip upload (AMC or BVH) in bytes.
  std::size_t max_upload_bytes = std::size_t{64} << 20;
};

// A motion file format an upload or an export is in.
enum class ClipFormat {
  kStored,  // exports: the format the clip was uploaded in
  kAmc,
  kBvh,
};

// "AMC", "BVH" (kStored: "stored").
std::string ClipFormatName(ClipFormat format);

// A parsed skeleton with its feature layout. `id` is 0 for a skeleton that came with a request
// and is not (yet) stored; `text` is what is (or would be) stored: the ASF text, or for a BVH
// the HIERARCHY section as WriteBvhHierarchy writes it.
struct ResolvedSkeleton {
  std::int64_t id = 0;
  ClipFormat format = ClipFormat::kAmc;  // kAmc: an ASF skeleton; kBvh: a BVH's
  std::string text;
  Skeleton skeleton;  // kAmc
  BvhSkeleton bvh;    // kBvh
  FeatureLayout layout;
  std::string name() const;  // the ASF's :name, a BVH's root joint
  int channel_count() const;
};

// The most poses GetPoses draws in one call.
inline constexpr int kMaxPoses = 64;

struct ActiveCodebook {
  std::int64_t version = 0;
  Codebook codebook;
};

// A clip parsed and featurised in memory, not stored.
struct AssembledClip {
  std::shared_ptr<const ResolvedSkeleton> skeleton;
  std::shared_ptr<const ActiveCodebook> codebook;  // whose FeatureConfig made `features`
  storage::EncodedAmc amc;  // the uploaded bytes (AMC or BVH); empty unless started for storage
  double fps = 0;
  int frame_count = 0;
  FeatureMatrix features;
  QuantizedClip quantized;  // under `codebook`
  Motion motion;            // the frames, for an example only (not started for storage)
};

class MotionEngine;

// Receives one clip's AMC or BVH text in chunks and parses each as it arrives. For storage, the
// bytes are also hashed and compressed as they arrive, on a second thread, and not kept. Not
// thread-safe; one per upload.
class ClipAssembler {
 public:
  // Feed the chunks, then Finish. Errors are sticky.
  absl::Status Feed(std::string chunk);
  absl::StatusOr<AssembledClip> Finish();

 private:
  friend class MotionEngine;
  // `skeleton` null: a BVH clip.
  ClipAssembler(std::shared_ptr<const ResolvedSkeleton> skeleton,
                std::shared_ptr<const ActiveCodebook> codebook, std::string name, double fps,
                std::size_t max_bytes, std::unique_ptr<internal::AmcEncodingThread> encoding);
  absl::StatusOr<Motion> FinishMotion();

  std::shared_ptr<const ResolvedSkeleton> skeleton_;
  std::shared_ptr<const ActiveCodebook> codebook_;
  std::string name_;
  double fps_;
  std::size_t max_bytes_;
  std::size_t bytes_ = 0;
  std::unique_ptr<internal::AmcEncodingThread> encoding_;  // null unless for storage
  std::variant<AmcReader, BvhReader> reader_;
  absl::Status status_;
};

struct SkeletonRegistration {
  std::int64_t id = 0;
  bool created = false;
  std::string name;
  int channel_count = 0;
};

// INVALID_ARGUMENT unless the name is non-empty and at most 256 bytes and the tag keys are
// non-empty and distinct.
absl::Status ValidateClipLabels(const ClipLabels& labels);

struct StoredClip {
  std::int64_t clip_id = 0;
  bool created = false;
  std::int64_t skeleton_id = 0;
  std::int64_t codebook_version = 0;
  int frame_count = 0;
  double fps = 0;
  std::vector<SymbolRun> runs;
  Histogram histogram{};
};

struct ClipDetails {
  storage::ClipRecord record;
  ClipFormat format = ClipFormat::kAmc;  // never kStored
  std::int64_t codebook_version = 0;
  std::vector<SymbolRun> runs;
  Histogram histogram{};
};

struct ClipListing {
  std::vector<ClipDetails> clips;  // without runs
  std::int64_t next_after_id = 0;  // 0 = last page
};

struct SearchParams {
  search::SearchOptions options;  // SearchById sets `exclude` from include_self
  bool include_self = false;      // SearchById only
  int query_poses = 0;            // SearchByExample only: 0..kMaxPoses stick figures of the query
};

struct SearchResult {
  std::int64_t codebook_version = 0;
  Histogram query_histogram{};
  std::vector<SymbolRun> query_runs;
  std::vector<search::SearchHit> hits;
  std::optional<StickFigures> query_poses;  // as SearchParams::query_poses asked
};

// The part of a stored clip a segment search uses as its query; unset bounds mean the clip's
// start and end.
struct SegmentQueryRange {
  std::optional<double> from_seconds;
  std::optional<double> to_seconds;
};

// A segment match placed in its clip's frames and seconds.
struct FoundSegment {
  search::SegmentMatch match;
  std::int64_t first_frame = 0;
  std::int64_t last_frame = 0;  // inclusive
  double start_seconds = 0;
  double end_seconds = 0;
};

struct SegmentResult {
  std::int64_t codebook_version = 0;
  double query_seconds = 0;  // the query windows' span
  std::vector<FoundSegment> matches;
};

struct TrainParams {
  storage::ClipFilter filter;  // which clips train; all are re-quantized
  std::uint64_t seed = 0;      // 0 = library default
  int restarts = 0;            // 0 = library default
  int max_iterations = 0;      // 0 = library default
};

struct TrainResult {
  std::int64_t codebook_version = 0;
  int training_clip_count = 0;
  std::int64_t training_window_count = 0;
  int requantized_clip_count = 0;
  double log_likelihood = 0;
};

// The bytes of an export, read a piece at a time: the stored ones, expanded as they are read,
// or a converted file held whole. Not thread-safe; movable.
class ExportBytes {
 public:
  explicit ExportBytes(storage::RawAmcReader stored);
  // `content_hash`: the lowercase hex SHA-256 of `converted`.
  ExportBytes(std::string converted, std::string content_hash);

  std::int64_t size() const;
  const std::string& content_hash() const;
  // As storage::RawAmcReader::Read.
  absl::StatusOr<std::size_t> Read(char* out, std::size_t capacity);

 private:
  std::optional<storage::RawAmcReader> stored_;
  std::string converted_;
  std::string content_hash_;
  std::size_t read_ = 0;
};

// A stored clip on its way out: its details (without runs) and its bytes. In the clip's own
// format the bytes are the uploaded ones and `bytes.content_hash()` is their SHA-256.
struct ClipExport {
  ClipDetails clip;
  ClipFormat format = ClipFormat::kAmc;  // never kStored
  ExportBytes bytes;
};

// What the engine has ingested since it was opened, through StoreClip.
struct IngestCounts {
  std::int64_t uploads = 0;  // successful StoreClip calls, new clips and repeats alike
  std::int64_t bytes = 0;    // their AMC bytes
  std::int64_t frames = 0;   // their AMC frames
};

struct EngineStats {
  storage::StoreStats store;
  std::int64_t database_bytes = 0;  // main file + write-ahead log
  std::shared_ptr<const ActiveCodebook> codebook;
};

class MotionEngine {
 public:
  // Opens the database, installs the default codebook if none is active, and loads the index.
  static absl::StatusOr<std::unique_ptr<MotionEngine>> Open(const EngineOptions& options);
  ~MotionEngine();

  // ASF skeletons only (a BVH clip's skeleton is stored with the clip).
  absl::StatusOr<SkeletonRegistration> RegisterSkeleton(std::string_view asf_text);
  // FAILED_PRECONDITION for an unknown id.
  absl::StatusOr<std::shared_ptr<const ResolvedSkeleton>> SkeletonById(std::int64_t id);
  // Parses an ASF skeleton without storing it.
  absl::StatusOr<std::shared_ptr<const ResolvedSkeleton>> ParseSkeleton(std::string_view asf_text);

  // An AMC clip of `skeleton` (INVALID_ARGUMENT for a BVH skeleton). `name` appears in error
  // messages; fps 0 means 120. Encodes the bytes for storage only when `for_storage` (uploads),
  // not for examples.
  absl::StatusOr<ClipAssembler> StartClip(std::shared_ptr<const ResolvedSkeleton> skeleton,
                                          std::string name, double fps, bool for_storage);
  // A BVH clip: its skeleton and frame rate come from the file. INVALID_ARGUMENT at Finish when
  // the joints cannot be placed in body parts (the message names them).
  absl::StatusOr<ClipAssembler> StartBvhClip(std::string name, bool for_storage);

  absl::StatusOr<StoredClip> StoreClip(AssembledClip clip, ClipLabels labels);
  absl::StatusOr<ClipDetails> GetClip(std::int64_t clip_id, bool with_runs);
  absl::StatusOr<ClipListing> ListClips(const storage::ClipFilter& filter, std::int64_t after_id,
                                        int limit);
  absl::Status DeleteClip(std::int64_t clip_id);

  absl::StatusOr<SearchResult> SearchById(std::int64_t clip_id, const SearchParams& params);
  absl::StatusOr<SearchResult> SearchByExample(const AssembledClip& example,
                                               const SearchParams& params);

  // Segment search (search/subsequence_search.h) with a stored clip's windows in `range` as the
  // query. NOT_FOUND for an unknown clip (the query's or options.clip_id); INVALID_ARGUMENT for a
  // bad range (the message names the bound) or options.
  absl::StatusOr<SegmentResult> FindSegments(std::int64_t clip_id, const SegmentQueryRange& range,
                                             const search::SegmentSearchOptions& options);
  absl::StatusOr<SegmentResult> FindSegmentsByExample(const AssembledClip& example,
                                                      const search::SegmentSearchOptions& options);

  absl::StatusOr<TrainResult> TrainCodebook(const TrainParams& params);
  absl::StatusOr<EngineStats> GetStats();

  // The stored skeleton (its ASF text as registered). NOT_FOUND for an unknown id.
  absl::StatusOr<storage::SkeletonRecord> GetSkeleton(std::int64_t skeleton_id);
  // An AMC clip as BVH is converted (core/bvh_writer.h: the AMC's joint positions, and for a CMU
  // skeleton its features, are kept). NOT_FOUND for an unknown clip; FAILED_PRECONDITION when
  // the clip was stored without its bytes (retain_raw_amc off); INVALID_ARGUMENT for a BVH clip
  // as AMC; DATA_LOSS for a damaged stored copy.
  absl::StatusOr<ClipExport> ExportClip(std::int64_t clip_id, ClipFormat format);
  // Stick figures of a stored clip at `count` evenly spaced frames (1..kMaxPoses), from its
  // stored bytes. Errors as ExportClip; INVALID_ARGUMENT for a count outside the range.
  absl::StatusOr<StickFigures> GetPoses(std::int64_t clip_id, int count);
  // A consistent copy of the database taken while everything else goes on (MotionStore::
  // Snapshot; no writer lock is held). `keep_going` may stop it between steps.
  absl::StatusOr<std::unique_ptr<storage::DatabaseSnapshot>> Backup(
      const std::function<absl::Status()>& keep_going);

  // Cheap figures for monitoring, safe to read at any time.
  IngestCounts ingest_counts() const;
  // Size of the database file and its write-ahead log, in bytes.
  std::int64_t database_bytes() const;

  std::shared_ptr<const ActiveCodebook> codebook() const;
  const search::ClipIndex& index() const { return index_; }
  std::size_t max_upload_bytes() const { return options_.max_upload_bytes; }
  // The storage layer, for tools and benchmarks that bulk-load the database directly; the
  // index does not see such writes until ReloadIndex.
  storage::MotionStore& store() { return *store_; }
  absl::Status ReloadIndex();

 private:
  MotionEngine(EngineOptions options, std::unique_ptr<storage::MotionStore> store);

  absl::Status InstallDefaultCodebookIfNeeded();
  // Re-quantizes every clip with `codebook`, activates `version` and reloads the index. Caller
  // holds write_mutex_.
  absl::Status ActivateLocked(std::int64_t version, const Codebook& codebook,
                              int* requantized_count);
  absl::Status ReloadIndexLocked();
  absl::StatusOr<ClipFormat> FormatOf(const storage::ClipRecord& record);
  // The clip's stored copy: FAILED_PRECONDITION when it was stored without its bytes.
  absl::StatusOr<storage::RawAmcReader> OpenStoredBytes(const ClipDetails& clip);
  // The stored AMC clip `amc` converted to BVH text.
  absl::StatusOr<std::string> AmcAsBvh(const storage::ClipRecord& record,
                                       storage::RawAmcReader& amc);
  absl::StatusOr<SearchResult> Search(const search::SearchQuery& query,
                                      std::optional<std::int64_t> exclude,
                                      const SearchParams& params, std::int64_t codebook_version);

  absl::StatusOr<SegmentResult> Segments(const search::SearchQuery& query,
                                         const search::SegmentSearchOptions& options,
                                         const ActiveCodebook& codebook);

  const EngineOptions options_;
  std::unique_ptr<storage::MotionStore> store_;
  search::ClipIndex index_;

  mutable std::mutex codebook_mutex_;  // guards codebook_ (the pointer, not the object)
  std::shared_ptr<const ActiveCodebook> codebook_;

  std::mutex skeleton_mutex_;  // guards skeletons_
  std::unordered_map<std::int64_t, std::shared_ptr<const ResolvedSkeleton>> skeletons_;

  std::mutex write_mutex_;  // serialises database writes with their index updates

  std::atomic<std::int64_t> ingested_uploads_{0};
  std::atomic<std::int64_t> ingested_bytes_{0};
  std::atomic<std::int64_t> ingested_frames_{0};
};

// "root:tx,ty,tz,rx,ry,rz;lowerback:rx,ry,rz;..." as storage records it; for a BVH
// "Hips:Xposition,...,Xrotation;...".
std::string ChannelLayoutOf(const Skeleton& skeleton);
std::string ChannelLayoutOf(const BvhSkeleton& skeleton);

// A stored skeleton's format, from its text: kBvh for a BVH's HIERARCHY section (which no ASF
// begins with), else kAmc.
ClipFormat SkeletonFormatOf(std::string_view stored_text);

// The skeleton of a BVH clip, as SkeletonById gives it for its stored text. INVALID_ARGUMENT naming
// the joints the rig mapping cannot place.
absl::StatusOr<std::shared_ptr<const ResolvedSkeleton>> ResolveBvhSkeleton(BvhSkeleton skeleton);

}  // namespace motionq::engine

#endif  // MOTIONQ_ENGINE_MOTION_ENGINE_H_
