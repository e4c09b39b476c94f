// MotionStore: the motion database behind the server, kept in one SQLite file.
//
// It persists skeletons, clips (metadata, tags, the raw AMC bytes zstd-compressed, the
// per-window features), one quantization (run-length symbol sequence + 8-bin histogram) per
// clip and codebook version, and the codebooks themselves (serialized motionq.v1.Codebook
// bytes; storage never parses them). Validation of ASF/AMC content is the caller's job:
// storage checks only what keeps the database consistent.
//
// Invariant: once a codebook is active, every clip has a quantization under it. PutClip
// therefore requires a quantization under the active version, and ActivateCodebook writes the
// quantizations of every clip and switches the active version in one transaction, so readers
// never see a mix of versions.
//
// Thread safety: a MotionStore is safe to use from many threads. Writes are serialized on one
// writer connection; reads run on a pool of reader connections and, thanks to WAL, proceed
// while a write is in progress. Every multi-row read runs inside one read transaction, so it
// sees one consistent snapshot. Several processes may open the same file (SQLite's locking
// and the busy timeout arbitrate), though one server process per file is the intended use.
//
// Durability: journal_mode=WAL, synchronous=FULL: once a write call returns OK, its data
// survives a crash or power loss. Each write call is one transaction: a crash in the middle
// leaves nothing of it behind.
//
// Errors: every method returns absl::Status / absl::StatusOr; nothing throws. Codes:
//   INVALID_ARGUMENT     malformed input (empty name, non-finite value, inconsistent sizes)
//   NOT_FOUND            no such skeleton / clip / codebook / quantization / raw AMC
//   FAILED_PRECONDITION  the file is not a SQLite database, not a motionq database, or has a
//                        schema newer than this binary; or an operation's precondition fails
//   ABORTED              the active codebook changed under the caller (re-quantize, retry)
//   DATA_LOSS            the database file is corrupt
//   UNAVAILABLE          the database stayed locked longer than the busy timeout
//   INTERNAL             any other SQLite or compression failure
#ifndef MOTIONQ_STORAGE_MOTION_STORE_H_
#define MOTIONQ_STORAGE_MOTION_STORE_H_

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/clip_labels.h"
#include "core/symbol.h"
#include "storage/raw_amc_encoder.h"
#include "storage/raw_amc_reader.h"

namespace motionq::storage {

struct StoreOptions {
  // Keep the uploaded AMC bytes (zstd-compressed). When false only their hash is kept and
  // GetRawAmc answers NOT_FOUND.
  bool retain_raw_amc = true;
  // zstd level for the raw AMC bytes: 1 (fastest) .. 19 (smallest). Uploads wait on it; on CMU
  // AMC text level 1 compresses 3.2x at about 400 MB/s (see the storage benchmark).
  int zstd_level = 1;
  // How long a call waits for a lock held by another connection before UNAVAILABLE.
  int busy_timeout_ms = 5000;
};

struct NewSkeleton {
  std::string name;
  std::string asf_text;
  // The frame column layout, e.g. "root:tx,ty,tz,rx,ry,rz;lowerback:rx,ry,rz;...".
  std::string channel_layout;
};

struct SkeletonRecord {
  std::int64_t id = 0;
  std::string name;
  std::string asf_text;
  std::string content_hash;  // lowercase hex SHA-256 of asf_text
  std::string channel_layout;
  std::int64_t created_at_unix_ms = 0;
};

// The clip's labels (tags returned sorted by key) and what its frames are.
struct ClipMetadata : ClipLabels {
  double fps = 0;  // > 0
  std::int64_t frame_count = 0;
  std::int64_t skeleton_id = 0;  // must exist
};

// A clip's symbols under one codebook version (the version is named by whoever holds it).
struct Quantization {
  std::vector<SymbolRun> runs;  // lengths > 0, summing to the clip's window count
  Histogram histogram{};        // non-negative, summing to 1
};

struct NewClip {
  ClipMetadata metadata;
  // From NewAmcEncoder / EncodeAmc: the hash is the clip's identity; the compressed bytes are
  // stored unless retention is off (then they may be absent).
  EncodedAmc amc;
  FeatureMatrix features;     // one row per window, at least one row
  double window_seconds = 0;  // > 0
  double stride_seconds = 0;  // > 0
  // The quantization and the version it is under: required, under the active version, when a
  // codebook is active (ABORTED otherwise); absent when none is (`codebook_version` is then
  // ignored; leave it 0).
  std::int64_t codebook_version = 0;
  std::optional<Quantization> quantization;
};

struct ClipRecord {
  std::int64_t id = 0;
  ClipMetadata metadata;
  std::string content_hash;  // lowercase hex SHA-256 of the AMC bytes
  std::int64_t created_at_unix_ms = 0;
  std::int64_t window_count = 0;
  double window_seconds = 0;
  double stride_seconds = 0;
  bool has_raw_amc = false;
};

// Exact-match filters; all given ones must hold (tags: every listed key=value).
struct ClipFilter {
  std::optional<std::string> label;
  std::optional<std::string> subject;
  Tags tags;
};

struct ClipPage {
  std::vector<ClipRecord> clips;  // ascending id
  std::int64_t next_cursor = 0;   // pass as after_id for the next page; 0 = no more
};

struct CodebookRecord {
  std::int64_t version = 0;  // 1, 2, ... in creation order
  std::int64_t created_at_unix_ms = 0;
  std::string serialized;  // motionq.v1.Codebook bytes
  bool active = false;
};

// What the server needs to build its in-memory search index, in one consistent snapshot.
struct IndexedClip {
  ClipRecord clip;
  Quantization quantization;  // under ActiveIndex::codebook_version
};
struct ActiveIndex {
  std::int64_t codebook_version = 0;  // 0 = no active codebook (then `clips` is empty)
  std::vector<IndexedClip> clips;     // ascending id
};

struct StoreStats {
  std::int64_t skeleton_count = 0;
  std::int64_t clip_count = 0;
  std::int64_t frame_count = 0;   // summed over clips
  std::int64_t window_count = 0;  // summed over clips
  std::int64_t codebook_count = 0;
  std::int64_t active_codebook_version = 0;  // 0 = none
  std::int64_t file_size_bytes = 0;          // main database file (page_count * page_size)
  int schema_version = 0;
};

class DatabaseSnapshot;

class MotionStore {
 public:
  // Opens (creating if absent) the database at `path` and applies pending schema migrations.
  // A file that is not SQLite, not motionq's, corrupt or newer than this binary is refused
  // and left untouched.
  static absl::StatusOr<std::unique_ptr<MotionStore>> Open(const std::string& path,
                                                           const StoreOptions& options = {});
  ~MotionStore();
  MotionStore(const MotionStore&) = delete;
  MotionStore& operator=(const MotionStore&) = delete;

  // The schema version this binary writes.
  static int LatestSchemaVersion();

  struct PutResult {
    std::int64_t id = 0;
    bool already_existed = false;
  };

  // Idempotent by content hash of the ASF text: the same text returns the existing id.
  absl::StatusOr<PutResult> PutSkeleton(const NewSkeleton& skeleton);
  absl::StatusOr<SkeletonRecord> GetSkeleton(std::int64_t id);

  // An encoder for NewClip::amc under this store's retention and compression options, for bytes
  // that arrive in chunks; EncodeAmc is the one-shot form.
  absl::StatusOr<RawAmcEncoder> NewAmcEncoder() const;
  absl::StatusOr<EncodedAmc> EncodeAmc(std::string_view amc_bytes) const;

  // Writes the clip and everything hanging off it in one transaction. Idempotent: the same
  // AMC bytes under the same skeleton and name return the existing clip unchanged.
  // INVALID_ARGUMENT when the store retains raw AMC but `clip.amc` was encoded without it.
  absl::StatusOr<PutResult> PutClip(const NewClip& clip);
  absl::StatusOr<ClipRecord> GetClip(std::int64_t clip_id);
  absl::StatusOr<FeatureMatrix> GetFeatures(std::int64_t clip_id);
  absl::StatusOr<Quantization> GetQuantization(std::int64_t clip_id, std::int64_t codebook_version);
  // The original AMC bytes; NOT_FOUND when the clip was stored with retention off.
  absl::StatusOr<std::string> GetRawAmc(std::int64_t clip_id);
  // The same bytes a piece at a time (storage/raw_amc_reader.h); the same errors.
  absl::StatusOr<RawAmcReader> OpenRawAmc(std::int64_t clip_id);
  // Clips with id > after_id matching `filter`, at most `limit` (1..1000) of them.
  absl::StatusOr<ClipPage> ListClips(const ClipFilter& filter, std::int64_t after_id, int limit);
  // Removes the clip, its tags, raw bytes, features and quantizations. NOT_FOUND if absent.
  absl::Status DeleteClip(std::int64_t clip_id);

  // Stores a codebook, inactive, and returns its version.
  absl::StatusOr<std::int64_t> AddCodebook(std::string serialized);
  absl::StatusOr<CodebookRecord> GetCodebook(std::int64_t version);
  absl::StatusOr<CodebookRecord> GetActiveCodebook();  // NOT_FOUND when none is active
  // In one transaction: writes (replacing) the quantizations in `by_clip_id` (keyed by clip
  // id) under `version`, checks that every clip now has one, and makes `version` active.
  // Nothing is changed on any error: ABORTED if a given clip no longer exists or some clip
  // (e.g. uploaded meanwhile) still lacks one (re-run over ForEachFeatures); NOT_FOUND for an
  // unknown `version`; INVALID_ARGUMENT when a quantization does not fit its clip.
  absl::Status ActivateCodebook(std::int64_t version,
                                const std::map<std::int64_t, Quantization>& by_clip_id);

  // Calls `fn` for every clip's features in ascending id order, over one snapshot; stops at
  // and returns the first non-OK status `fn` returns. Runs on a reader connection: `fn` may
  // call other read methods but should not wait on writes from this thread.
  absl::Status ForEachFeatures(
      const std::function<absl::Status(std::int64_t clip_id, const FeatureMatrix&)>& fn);

  // Every clip with its histogram under the active codebook.
  absl::StatusOr<ActiveIndex> LoadActiveIndex();

  absl::StatusOr<StoreStats> GetStats();

  // A consistent copy of the whole database, taken while reads and writes go on
  // (storage/database_snapshot.h): a temporary file beside the database, unlinked once open.
  // `keep_going` runs between steps of the copy; a non-OK status from it stops the copy, removes
  // the file and is returned. RESOURCE_EXHAUSTED when the disk is full; the file is removed on
  // every error.
  absl::StatusOr<std::unique_ptr<DatabaseSnapshot>> Snapshot(
      const std::function<absl::Status()>& keep_going);

  // Runs SQLite's full integrity check (reads the whole file: slow on a large database).
  // DATA_LOSS with SQLite's first findings when the file is damaged.
  absl::Status CheckIntegrity();

 private:
  class Impl;
  explicit MotionStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace motionq::storage

#endif  // MOTIONQ_STORAGE_MOTION_STORE_H_
