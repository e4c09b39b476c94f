#include "storage/motion_store.h"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <set>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "storage/database_snapshot.h"
#include "storage/internal/codec.h"
#include "storage/internal/compression.h"
#include "storage/internal/content_hash.h"
#include "storage/internal/schema.h"
#include "storage/internal/sqlite.h"
#include "util/status.h"

namespace motionq::storage {
namespace {

using internal::Connection;
using internal::ScopedStatement;
using internal::Transaction;

constexpr int kMaxListLimit = 1000;
constexpr std::size_t kMaxFilterTags = 16;
constexpr std::size_t kMaxIdleReaders = 8;
constexpr double kHistogramSumTolerance = 1e-6;

std::int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The clips columns ReadClipRow expects, in order.
constexpr char kClipColumns[] =
    "clips.id, clips.skeleton_id, clips.name, clips.subject, clips.label, clips.fps, "
    "clips.frame_count, clips.content_hash, clips.created_at_unix_ms, clips.window_count, "
    "clips.window_seconds, clips.stride_seconds, clips.has_raw_amc";
constexpr int kClipColumnCount = 13;

ClipRecord ReadClipRow(const internal::Statement& row) {
  ClipRecord clip;
  clip.id = row.ColumnInt64(0);
  clip.metadata.skeleton_id = row.ColumnInt64(1);
  clip.metadata.name = row.ColumnText(2);
  clip.metadata.subject = row.ColumnText(3);
  clip.metadata.label = row.ColumnText(4);
  clip.metadata.fps = row.ColumnDouble(5);
  clip.metadata.frame_count = row.ColumnInt64(6);
  clip.content_hash = row.ColumnText(7);
  clip.created_at_unix_ms = row.ColumnInt64(8);
  clip.window_count = row.ColumnInt64(9);
  clip.window_seconds = row.ColumnDouble(10);
  clip.stride_seconds = row.ColumnDouble(11);
  clip.has_raw_amc = row.ColumnInt64(12) != 0;
  return clip;
}

// Fills the tags of `items` (ascending clip id; `record(item)` gives its ClipRecord) from one
// ordered scan of clip_tags over the id range they span.
template <typename Item, typename RecordOf>
absl::Status AttachTags(Connection& connection, std::vector<Item>& items, RecordOf record) {
  if (items.empty()) return absl::OkStatus();
  MOTIONQ_ASSIGN_OR_RETURN(
      ScopedStatement tags,
      connection.Prepare("SELECT clip_id, key, value FROM clip_tags WHERE clip_id BETWEEN ? AND ? "
                         "ORDER BY clip_id, key"));
  tags->BindInt64(1, record(items.front()).id).BindInt64(2, record(items.back()).id);
  std::size_t next = 0;
  while (true) {
    MOTIONQ_ASSIGN_OR_RETURN(bool has_row, tags->Step());
    if (!has_row) break;
    std::int64_t clip_id = tags->ColumnInt64(0);
    while (next < items.size() && record(items[next]).id < clip_id) ++next;
    if (next == items.size()) break;
    ClipRecord& clip = record(items[next]);
    if (clip.id == clip_id) {
      clip.metadata.tags.emplace_back(tags->ColumnText(1), tags->ColumnText(2));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<std::optional<std::int64_t>> ActiveVersion(Connection& connection) {
  MOTIONQ_ASSIGN_OR_RETURN(ScopedStatement active,
                           connection.Prepare("SELECT version FROM active_codebook"));
  MOTIONQ_ASSIGN_OR_RETURN(bool has_row, active->Step());
  if (!has_row) return std::nullopt;
  return active->ColumnInt64(0);
}

absl::Status ClipNotFound(std::int64_t clip_id) {
  return absl::NotFoundError(absl::StrCat("clip ", clip_id, " not found"));
}

bool Finite(double value) { return std::isfinite(value); }

// Checks runs and histogram of one quantization over `window_count` windows.
absl::Status ValidateQuantization(const Quantization& quantization, std::int64_t window_count,
                                  const std::string& what) {
  const std::vector<SymbolRun>& runs = quantization.runs;
  const Histogram& histogram = quantization.histogram;
  std::int64_t covered = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (static_cast<int>(runs[i].symbol) >= kSymbolCount) {
      return absl::InvalidArgumentError(absl::StrCat(
          what, ": run ", i, " has symbol ", static_cast<int>(runs[i].symbol), "; expected 0..7"));
    }
    if (runs[i].length == 0) {
      return absl::InvalidArgumentError(absl::StrCat(what, ": run ", i, " has length 0"));
    }
    covered += runs[i].length;
  }
  if (covered != window_count) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, ": runs cover ", covered, " windows; the clip has ", window_count));
  }
  double sum = 0;
  for (int s = 0; s < kSymbolCount; ++s) {
    if (!Finite(histogram[s]) || histogram[s] < 0) {
      return absl::InvalidArgumentError(absl::StrCat(what, ": histogram bin ", s, " is ",
                                                     histogram[s],
                                                     "; expected a finite non-negative value"));
    }
    sum += histogram[s];
  }
  if (std::abs(sum - 1.0) > kHistogramSumTolerance) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, ": histogram sums to ", sum, "; expected 1"));
  }
  return absl::OkStatus();
}

absl::Status ValidateTags(const Tags& tags, const std::string& what) {
  std::set<std::string_view> keys;
  for (const auto& [key, value] : tags) {
    if (key.empty()) return absl::InvalidArgumentError(absl::StrCat(what, ": empty tag key"));
    if (!keys.insert(key).second) {
      return absl::InvalidArgumentError(absl::StrCat(what, ": tag key \"", key, "\" repeated"));
    }
  }
  return absl::OkStatus();
}

absl::Status ValidateNewClip(const NewClip& clip) {
  const ClipMetadata& m = clip.metadata;
  if (m.name.empty()) return absl::InvalidArgumentError("clip: empty name");
  std::string what = absl::StrCat("clip \"", m.name, "\"");
  if (!Finite(m.fps) || m.fps <= 0) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": fps ", m.fps, "; expected > 0"));
  }
  if (m.frame_count < 0) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": negative frame count"));
  }
  MOTIONQ_RETURN_IF_ERROR(ValidateTags(m.tags, what));
  if (clip.features.rows() == 0) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": no feature windows"));
  }
  if (!clip.features.allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": non-finite feature value"));
  }
  if (!Finite(clip.window_seconds) || clip.window_seconds <= 0 || !Finite(clip.stride_seconds) ||
      clip.stride_seconds <= 0) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": window ", clip.window_seconds,
                                                   " s / stride ", clip.stride_seconds,
                                                   " s; expected both > 0"));
  }
  if (clip.quantization.has_value()) {
    MOTIONQ_RETURN_IF_ERROR(ValidateQuantization(*clip.quantization, clip.features.rows(), what));
  }
  return absl::OkStatus();
}

absl::Status WrapOpenError(const absl::Status& status, const std::string& path) {
  if (status.ok()) return status;
  absl::string_view detail = status.message();
  absl::ConsumePrefix(&detail, path + ": ");  // the new message leads with the path already
  return absl::Status(status.code(),
                      absl::StrCat("cannot open ", path, " as a motionq database: ", detail));
}

}  // namespace

class MotionStore::Impl {
 public:
  Impl(std::string path, StoreOptions options, std::unique_ptr<Connection> writer)
      : path_(std::move(path)), options_(options), writer_(std::move(writer)) {}

  const StoreOptions& options() const { return options_; }
  const std::string& path() const { return path_; }

  // Runs `fn(Connection&)` on the writer connection, one caller at a time.
  template <typename Fn>
  auto Write(Fn&& fn) {
    std::lock_guard<std::mutex> lock(writer_mutex_);
    return fn(*writer_);
  }

  // Runs `fn(Connection&)` on a pooled reader connection, opening one if none is idle.
  template <typename Fn>
  auto Read(Fn&& fn) -> decltype(fn(std::declval<Connection&>())) {
    absl::StatusOr<std::unique_ptr<Connection>> reader = AcquireReader();
    if (!reader.ok()) return reader.status();
    auto result = fn(**reader);
    ReleaseReader(std::move(*reader));
    return result;
  }

 private:
  absl::StatusOr<std::unique_ptr<Connection>> AcquireReader() {
    {
      std::lock_guard<std::mutex> lock(pool_mutex_);
      if (!idle_readers_.empty()) {
        std::unique_ptr<Connection> reader = std::move(idle_readers_.back());
        idle_readers_.pop_back();
        return reader;
      }
    }
    MOTIONQ_ASSIGN_OR_RETURN(
        std::unique_ptr<Connection> reader,
        Connection::Open(path_, Connection::Mode::kReadWriteCreate, options_.busy_timeout_ms));
    // Read-write at the file level so the reader can recover a WAL index if it must, but
    // refusing writes: every write goes through the writer connection.
    MOTIONQ_RETURN_IF_ERROR(reader->Execute("PRAGMA query_only = ON"));
    return reader;
  }

  void ReleaseReader(std::unique_ptr<Connection> reader) {
    std::lock_guard<std::mutex> lock(pool_mutex_);
    if (idle_readers_.size() < kMaxIdleReaders) idle_readers_.push_back(std::move(reader));
  }

  const std::string path_;
  const StoreOptions options_;
  std::mutex writer_mutex_;
  std::unique_ptr<Connection> writer_;  // declared before the pool: closes last
  std::mutex pool_mutex_;
  std::vector<std::unique_ptr<Connection>> idle_readers_;
};

MotionStore::MotionStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MotionStore::~MotionStore() = default;

int MotionStore::LatestSchemaVersion() { return internal::LatestSchemaVersion(); }

absl::StatusOr<std::unique_ptr<MotionStore>> MotionStore::Open(const std::string& path,
                                                               const StoreOptions& options) {
  if (options.zstd_level < kMinZstdLevel || options.zstd_level > kMaxZstdLevel) {
    return absl::InvalidArgumentError(absl::StrCat("StoreOptions.zstd_level ", options.zstd_level,
                                                   " is not in ", kMinZstdLevel, "..",
                                                   kMaxZstdLevel));
  }
  if (options.busy_timeout_ms < 0) {
    return absl::InvalidArgumentError("StoreOptions.busy_timeout_ms is negative");
  }
  absl::StatusOr<std::unique_ptr<Connection>> writer =
      Connection::Open(path, Connection::Mode::kReadWriteCreate, options.busy_timeout_ms);
  if (!writer.ok()) return WrapOpenError(writer.status(), path);
  Connection& db = **writer;

  // Everything up to the migrations only reads, so a file refused here is left as it was.
  absl::StatusOr<int> version = internal::ReadSchemaVersion(db);
  if (!version.ok()) return WrapOpenError(version.status(), path);
  if (*version > internal::LatestSchemaVersion()) {
    return absl::FailedPreconditionError(
        absl::StrCat(path, ": database schema version ", *version,
                     " is newer than the newest this binary knows (",
                     internal::LatestSchemaVersion(), "); upgrade motionq"));
  }
  absl::StatusOr<std::string> journal_mode = db.QueryText("PRAGMA journal_mode");
  if (!journal_mode.ok()) return WrapOpenError(journal_mode.status(), path);
  if (*journal_mode != "wal") {
    journal_mode = db.QueryText("PRAGMA journal_mode = WAL");
    if (!journal_mode.ok()) return WrapOpenError(journal_mode.status(), path);
    if (*journal_mode != "wal") {
      return absl::FailedPreconditionError(
          absl::StrCat(path, ": cannot switch to WAL journal mode (got ", *journal_mode, ")"));
    }
  }
  MOTIONQ_RETURN_IF_ERROR(
      WrapOpenError(db.Execute("PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON"), path));
  MOTIONQ_RETURN_IF_ERROR(
      WrapOpenError(internal::MigrateTo(db, internal::LatestSchemaVersion()), path));
  return std::unique_ptr<MotionStore>(
      new MotionStore(std::make_unique<Impl>(path, options, std::move(*writer))));
}

// --- Skeletons ---

absl::StatusOr<MotionStore::PutResult> MotionStore::PutSkeleton(const NewSkeleton& skeleton) {
  if (skeleton.name.empty()) return absl::InvalidArgumentError("skeleton: empty name");
  if (skeleton.asf_text.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("skeleton \"", skeleton.name, "\": empty ASF text"));
  }
  std::string hash = internal::Sha256Hex(skeleton.asf_text);
  return impl_->Write([&](Connection& db) -> absl::StatusOr<PutResult> {
    MOTIONQ_ASSIGN_OR_RETURN(Transaction transaction,
                             Transaction::Begin(db, Transaction::Kind::kWrite));
    {
      MOTIONQ_ASSIGN_OR_RETURN(ScopedStatement existing,
                               db.Prepare("SELECT id FROM skeletons WHERE content_hash = ?"));
      MOTIONQ_ASSIGN_OR_RETURN(bool found, existing->BindText(1, hash).Step());
      if (found) return PutResult{existing->ColumnInt64(0), true};
    }
    MOTIONQ_ASSIGN_OR_RETURN(
        ScopedStatement insert,
        db.Prepare("INSERT INTO skeletons (name, asf_text, content_hash, channel_layout, "
                   "created_at_unix_ms) VALUES (?, ?, ?, ?, ?)"));
    MOTIONQ_RETURN_IF_ERROR(insert->BindText(1, skeleton.name)
                                .BindText(2, skeleton.asf_text)
                                .BindText(3, hash)
                                .BindText(4, skeleton.channel_layout)
                                .BindInt64(5, NowUnixMs())
                                .Run());
    std::int64_t id = db.LastInsertRowId();
    MOTIONQ_RETURN_IF_ERROR(transaction.Commit());
    return PutResult{id, false};
  });
}

absl::StatusOr<SkeletonRecord> MotionStore::GetSkeleton(std::int64_t id) {
  return impl_->Read([&](Connection& db) -> absl::StatusOr<SkeletonRecord> {
    MOTIONQ_ASSIGN_OR_RETURN(
        ScopedStatement select,
        db.Prepare("SELECT name, asf_text, content_hash, channel_layout, created_at_unix_ms "
                   "FROM skeletons WHERE id = ?"));
    MOTIONQ_ASSIGN_OR_RETURN(bool found, select->BindInt64(1, id).Step());
    if (!found) return absl::NotFoundError(absl::StrCat("skeleton ", id, " not found"));
    return SkeletonRecord{id,
                          std::string(select->ColumnText(0)),
                          std::string(select->ColumnText(1)),
                          std::string(select->ColumnText(2)),
                          std::string(select->ColumnText(3)),
                          select->ColumnInt64(4)};
  });
}

// --- Clips ---

absl::StatusOr<MotionStore::PutResult> MotionStore::PutClip(const NewClip& clip) {
  MOTIONQ_RETURN_IF_ERROR(ValidateNewClip(clip));
  const ClipMetadata& m = clip.metadata;
  const std::string& hash = clip.amc.content_hash;
  const bool retain = impl_->options().retain_raw_amc;
  if (retain && !clip.amc.compressed) {
    return absl::InvalidArgumentError(absl::StrCat(
        "clip \"", m.name, "\": the AMC was encoded without its bytes, but this store keeps them"));
  }
  // Encoding happens before taking the writer lock.
  std::string features = internal::EncodeFeatures(clip.features);

  return impl_->Write([&](Connection& db) -> absl::StatusOr<PutResult> {
    MOTIONQ_ASSIGN_OR_RETURN(Transaction transaction,
                             Transaction::Begin(db, Transaction::Kind::kWrite));
    {
      MOTIONQ_ASSIGN_OR_RETURN(
          ScopedStatement existing,
          db.Prepare("SELECT id FROM clips WHERE skeleton_id = ? AND name = ? AND "
                     "content_hash = ?"));
      MOTIONQ_ASSIGN_OR_RETURN(
          bool found,
          existing->BindInt64(1, m.skeleton_id).BindText(2, m.name).BindText(3, hash).Step());
      if (found) return PutResult{existing->ColumnInt64(0), true};
    }
    {
      MOTIONQ_ASSIGN_OR_RETURN(ScopedStatement skeleton,
                               db.Prepare("SELECT 1 FROM skeletons WHERE id = ?"));
      MOTIONQ_ASSIGN_OR_RETURN(bool found, skeleton->BindInt64(1, m.skeleton_id).Step());
      if (!found) {
        return absl::NotFoundError(
            absl::StrCat("clip \"", m.name, "\": skeleton ", m.skeleton_id, " not found"));
      }
    }
    MOTIONQ_ASSIGN_OR_RETURN(std::optional<std::int64_t> active, ActiveVersion(db));
    std::optional<std::int64_t> given;
    if (clip.quantization.has_value()) given = clip.codebook_version;
    if (given != active) {
      return absl::AbortedError(
          absl::StrCat("clip \"", m.name, "\": quantized under codebook ",
                       given.has_value() ? absl::StrCat("version ", *given) : "(none)",
                       " but the active codebook is ",
                       active.has_value() ? absl::StrCat("version ", *active) : "(none)",
                       "; quantize under the active codebook and retry"));
    }

    MOTIONQ_ASSIGN_OR_RETURN(
        ScopedStatement insert,
        db.Prepare("INSERT INTO clips (skeleton_id, name, subject, label, fps, frame_count, "
                   "content_hash, created_at_unix_ms, window_count, window_seconds, "
                   "stride_seconds, has_raw_amc) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"));
    MOTIONQ_RETURN_IF_ERROR(insert->BindInt64(1, m.skeleton_id)
                                .BindText(2, m.name)
                                .BindText(3, m.subject)
                                .BindText(4, m.label)
                                .BindDouble(5, m.fps)
                                .BindInt64(6, m.frame_count)
                                .BindText(7, hash)
                                .BindInt64(8, NowUnixMs())
                                .BindInt64(9, clip.features.rows())
                                .BindDouble(10, clip.window_seconds)
                                .BindDouble(11, clip.stride_seconds)
                                .BindInt64(12, retain ? 1 : 0)
                                .Run());
    std::int64_t id = db.LastInsertRowId();

    MOTIONQ_ASSIGN_OR_RETURN(
        ScopedStatement tag,
        db.Prepare("INSERT INTO clip_tags (clip_id, key, value) VALUES (?, ?, ?)"));
    for (const auto& [key, value] : m.tags) {
      MOTIONQ_RETURN_IF_ERROR(tag->BindInt64(1, id).BindText(2, key).BindText(3, value).Run());
      tag->Reset();
    }
    if (retain) {
      MOTIONQ_ASSIGN_OR_RETURN(
          ScopedStatement raw,
          db.Prepare("INSERT INTO clip_raw_amc (clip_id, size, compressed, codec) "
                     "VALUES (?, ?, ?, ?)"));
      MOTIONQ_RETURN_IF_ERROR(raw->BindInt64(1, id)
                                  .BindInt64(2, clip.amc.size)
                                  .BindBlob(3, clip.amc.zstd)
                                  .BindText(4, internal::RawCodecName(internal::RawCodec::kZstd))
                                  .Run());
    }
    MOTIONQ_ASSIGN_OR_RETURN(
        ScopedStatement feature_row,
        db.Prepare("INSERT INTO clip_features (clip_id, features) VALUES (?, ?)"));
    MOTIONQ_RETURN_IF_ERROR(feature_row->BindInt64(1, id).BindBlob(2, features).Run());
    if (clip.quantization.has_value()) {
      MOTIONQ_ASSIGN_OR_RETURN(
          ScopedStatement quantization,
          db.Prepare("INSERT INTO quantizations (clip_id, codebook_version, runs, histogram) "
                     "VALUES (?, ?, ?, ?)"));
      MOTIONQ_RETURN_IF_ERROR(
          quantization->BindInt64(1, id)
              .BindInt64(2, clip.codebook_version)
              .BindBlob(3, internal::EncodeRuns(clip.quantization->runs))
              .BindBlob(4, internal::EncodeHistogram(clip.quantization->histogram))
              .Run());
    }
    MOTIONQ_RETURN_IF_ERROR(transaction.Commit());
    return PutResult{id, false};
  });
}

absl::StatusOr<RawAmcEncoder> MotionStore::NewAmcEncoder() const {
  return RawAmcEncoder::Create(impl_->options().retain_raw_amc, impl_->options().zstd_level);
}

absl::StatusOr<EncodedAmc> MotionStore::EncodeAmc(std::string_view amc_bytes) const {
  return storage::EncodeAmc(amc_bytes, impl_->options().retain_raw_amc,
                            impl_->options().zstd_level);
}

absl::StatusOr<ClipRecord> MotionStore::GetClip(std::int64_t clip_id) {
  return impl_->Read([&](Connection& db) -> absl::StatusOr<ClipRecord> {
    MOTIONQ_ASSIGN_OR_RETURN(Transaction transaction,
                             Transaction::Begin(db, Transaction::Kind::kRead));
    std::vector<ClipRecord> clips;
    {
      MOTIONQ_ASSIGN_OR_RETURN(
          ScopedStatement select,
          db.Prepare(absl::StrCat("SELECT ", kClipColumns, " FROM clips WHERE id = ?")));
      MOTIONQ_ASSIGN_OR_RETURN(bool found, select->BindInt64(1, clip_id).Step());
      if (!found) return ClipNotFound(clip_id);
      clips.push_back(ReadClipRow(*select));
    }
    MOTIONQ_RETURN_IF_ERROR(AttachTags(db, clips, [](ClipRecord& c) -> ClipRecord& { return c; }));
    MOTIONQ_RETURN_IF_ERROR(transaction.Commit());
    return std::move(clips.front());
  });
}

absl::StatusOr<FeatureMatrix> MotionStore::GetFeatures(std::int64_t clip_id) {
  return impl_->Read([&](Connection& db) -> absl::StatusOr<FeatureMatrix> {
    MOTIONQ_ASSIGN_OR_RETURN(ScopedStatement select,
                             db.Prepare("SELECT features FROM clip_features WHERE clip_id = ?"));
    MOTIONQ_ASSIGN_OR_RETURN(bool found, select->BindInt64(1, clip_id).Step());
    if (!found) return ClipNotFound(clip_id);
    return internal::DecodeFeatures(select->ColumnBlob(0));
  });
}

absl::StatusOr<Quantization> MotionStore::GetQuantization(std::int64_t clip_id,
                                                          std::int64_t codebook_version) {
  return impl_->Read([&](Connection& db) -> absl::StatusOr<Quantization> {
    MOTIONQ_ASSIGN_OR_RETURN(
        ScopedStatement select,
        db.Prepare("SELECT runs, histogram FROM quantizations WHERE clip_id = ? AND "
                   "codebook_version = ?"));
    MOTIONQ_ASSIGN_OR_RETURN(bool found,
                             select->BindInt64(1, clip_id).BindInt64(2, codebook_version).Step());
    if (!found) {
      return absl::NotFoundError(absl::StrCat("no quantization of clip ", clip_id,
                                              " under codebook version ", codebook_version));
    }
    Quantization quantization;
    MOTIONQ_ASSIGN_OR_RETURN(quantization.runs, internal::DecodeRuns(select->ColumnBlob(0)));
    MOTIONQ_ASSIGN_OR_RETURN(quantization.histogram,
                             internal::DecodeHistogram(select->ColumnBlob(1)));
    return quantization;
  });
}

absl::StatusOr<RawAmcReader> MotionStore::OpenRawAmc(std::int64_t clip_id) {
  return impl_->Read([&](Connection& db) -> absl::StatusOr<RawAmcReader> {
    MOTIONQ_ASSIGN_OR_RETURN(
        ScopedStatement select,
        db.Prepare("SELECT clips.content_hash, raw.size, raw.compressed, raw.codec FROM clips "
                   "LEFT JOIN clip_raw_amc AS raw ON raw.clip_id = clips.id WHERE clips.id = ?"));
    MOTIONQ_ASSIGN_OR_RETURN(bool found, select->BindInt64(1, clip_id).Step());
    if (!found) return ClipNotFound(clip_id);
    if (select->ColumnIsNull(1)) {
      return absl::NotFoundError(absl::StrCat(
          "clip ", clip_id, " was stored without its raw AMC (raw retention was off)"));
    }
    MOTIONQ_ASSIGN_OR_RETURN(internal::RawCodec codec,
                             internal::ParseRawCodec(select->ColumnText(3)));
    const std::int64_t size = select->ColumnInt64(1);
    if (size < 0) {
      return absl::DataLossError(absl::StrCat("clip ", clip_id, ": raw AMC size ", size));
    }
    MOTIONQ_ASSIGN_OR_RETURN(
        internal::Decompressor decompressor,
        internal::Decompressor::Create(codec, std::string(select->ColumnBlob(2)),
                                       static_cast<std::size_t>(size)));
    return RawAmcReader(std::make_unique<internal::Decompressor>(std::move(decompressor)), size,
                        std::string(select->ColumnText(0)));
  });
}

absl::StatusOr<std::string> MotionStore::GetRawAmc(std::int64_t clip_id) {
  MOTIONQ_ASSIGN_OR_RETURN(RawAmcReader reader, OpenRawAmc(clip_id));
  return reader.ReadAll();
}

absl::StatusOr<ClipPage> MotionStore::ListClips(const ClipFilter& filter, std::int64_t after_id,
                                                int limit) {
  if (limit < 1 || limit > kMaxListLimit) {
    return absl::InvalidArgumentError(
        absl::StrCat("list limit ", limit, " is not in 1..", kMaxListLimit));
  }
  if (after_id < 0) return absl::InvalidArgumentError("list cursor is negative");
  if (filter.tags.size() > kMaxFilterTags) {
    return absl::InvalidArgumentError(
        absl::StrCat("filter has ", filter.tags.size(), " tags; at most ", kMaxFilterTags));
  }
  MOTIONQ_RETURN_IF_ERROR(ValidateTags(filter.tags, "filter"));
  // The SQL text depends only on which filters are present, so the statement cache holds a
  // bounded number of variants.
  std::string sql = absl::StrCat("SELECT ", kClipColumns, " FROM clips WHERE id > ?");
  if (filter.label.has_value()) absl::StrAppend(&sql, " AND label = ?");
  if (filter.subject.has_value()) absl::StrAppend(&sql, " AND subject = ?");
  for (std::size_t i = 0; i < filter.tags.size(); ++i) {
    absl::StrAppend(&sql,
                    " AND EXISTS (SELECT 1 FROM clip_tags AS t WHERE t.clip_id = clips.id AND "
                    "t.key = ? AND t.value = ?)");
  }
  absl::StrAppend(&sql, " ORDER BY id LIMIT ?");

  return impl_->Read([&](Connection& db) -> absl::StatusOr<ClipPage> {
    MOTIONQ_ASSIGN_OR_RETURN(Transaction transaction,
                             Transaction::Begin(db, Transaction::Kind::kRead));
    ClipPage page;
    {
      MOTIONQ_ASSIGN_OR_RETURN(ScopedStatement select, db.Prepare(sql));
      int index = 1;
      select->BindInt64(index++, after_id);
      if (filter.label.has_value()) select->BindText(index++, *filter.label);
      if (filter.subject.has_value()) select->BindText(index++, *filter.subject);
      for (const auto& [key, value] : filter.tags) {
        select->BindText(index, key).BindText(index + 1, value);
        index += 2;
      }
      select->BindInt64(index, limit + 1);  // one extra row tells whether a next page exists
      while (true) {
        MOTIONQ_ASSIGN_OR_RETURN(bool has_row, select->Step());
        if (!has_row) break;
        if (static_cast<int>(page.clips.size()) == limit) {
          page.next_cursor = page.clips.back().id;
          break;
        }
        page.clips.push_back(ReadClipRow(*select));
      }
    }
    MOTIONQ_RETURN_IF_ERROR(
        AttachTags(db, page.clips, [](ClipRecord& c) -> ClipRecord& { return c; }));
    MOTIONQ_RETURN_IF_ERROR(transaction.Commit());
    return page;
  });
}

absl::Status MotionStore::DeleteClip(std::int64_t clip_id) {
  return impl_->Write([&](Connection& db) -> absl::Status {
    MOTIONQ_ASSIGN_OR_RETURN(Transaction transaction,
                             Transaction::Begin(db, Transaction::Kind::kWrite));
    {
      // Tags, raw bytes, features and quantizations go with it: ON DELETE CASCADE.
      MOTIONQ_ASSIGN_OR_RETURN(ScopedStatement remove,
                               db.Prepare("DELETE FROM clips WHERE id = ?"));
      MOTIONQ_RETURN_IF_ERROR(remove->BindInt64(1, clip_id).Run());
    }
    if (db.Changes() == 0) return ClipNotFound(clip_id);
    return transaction.Commit();
  });
}

// --- Codebooks ---

absl::StatusOr<std::int64_t> MotionStore::AddCodebook(std::string serialized) {
  if (serialized.empty()) return absl::InvalidArgumentError("codebook: empty serialized model");
  return impl_->Write([&](Connection& db) -> absl::StatusOr<std::int64_t> {
    MOTIONQ_ASSIGN_OR_RETURN(Transaction transaction,
                             Transaction::Begin(db, Transaction::Kind::kWrite));
    {
      MOTIONQ_ASSIGN_OR_RETURN(
          ScopedStatement insert,
          db.Prepare("INSERT INTO codebooks (version, created_at_unix_ms, model) "
                     "SELECT coalesce(max(version), 0) + 1, ?, ? FROM codebooks"));
      MOTIONQ_RETURN_IF_ERROR(insert->BindInt64(1, NowUnixMs()).BindBlob(2, serialized).Run());
    }
    std::int64_t version = db.LastInsertRowId();
    MOTIONQ_RETURN_IF_ERROR(transaction.Commit());
    return version;
  });
}

namespace {

constexpr char kCodebookSelect[] =
    "SELECT codebooks.version, codebooks.created_at_unix_ms, codebooks.model, "
    "codebooks.version IS (SELECT version FROM active_codebook) FROM codebooks ";

CodebookRecord ReadCodebookRow(const internal::Statement& row) {
  return CodebookRecord{row.ColumnInt64(0), row.ColumnInt64(1), std::string(row.ColumnBlob(2)),
                        row.ColumnInt64(3) != 0};
}

}  // namespace

absl::StatusOr<CodebookRecord> MotionStore::GetCodebook(std::int64_t version) {
  return impl_->Read([&](Connection& db) -> absl::StatusOr<CodebookRecord> {
    MOTIONQ_ASSIGN_OR_RETURN(
        ScopedStatement select,
        db.Prepare(absl::StrCat(kCodebookSelect, "WHERE codebooks.version = ?")));
    MOTIONQ_ASSIGN_OR_RETURN(bool found, select->BindInt64(1, version).Step());
    if (!found)
      return absl::NotFoundError(absl::StrCat("codebook version ", version, " not found"));
    return ReadCodebookRow(*select);
  });
}

absl::StatusOr<CodebookRecord> MotionStore::GetActiveCodebook() {
  return impl_->Read([&](Connection& db) -> absl::StatusOr<CodebookRecord> {
    MOTIONQ_ASSIGN_OR_RETURN(
        ScopedStatement select,
        db.Prepare(absl::StrCat(
            kCodebookSelect, "WHERE codebooks.version = (SELECT version FROM active_codebook)")));
    MOTIONQ_ASSIGN_OR_RETURN(bool found, select->Step());
    if (!found) return absl::NotFoundError("no codebook is active");
    return ReadCodebookRow(*select);
  });
}

absl::Status MotionStore::ActivateCodebook(std::int64_t version,
                                           const std::map<std::int64_t, Quantization>& by_clip_id) {
  return impl_->Write([&](Connection& db) -> absl::Status {
    MOTIONQ_ASSIGN_OR_RETURN(Transaction transaction,
                             Transaction::Begin(db, Transaction::Kind::kWrite));
    {
      MOTIONQ_ASSIGN_OR_RETURN(ScopedStatement codebook,
                               db.Prepare("SELECT 1 FROM codebooks WHERE version = ?"));
      MOTIONQ_ASSIGN_OR_RETURN(bool found, codebook->BindInt64(1, version).Step());
      if (!found) {
        return absl::NotFoundError(absl::StrCat("codebook version ", version, " not found"));
      }
    }
    MOTIONQ_ASSIGN_OR_RETURN(ScopedStatement windows,
                             db.Prepare("SELECT window_count FROM clips WHERE id = ?"));
    MOTIONQ_ASSIGN_OR_RETURN(
        ScopedStatement upsert,
        db.Prepare("INSERT OR REPLACE INTO quantizations (clip_id, codebook_version, runs, "
                   "histogram) VALUES (?, ?, ?, ?)"));
    for (const auto& [clip_id, q] : by_clip_id) {
      MOTIONQ_ASSIGN_OR_RETURN(bool found, windows->BindInt64(1, clip_id).Step());
      if (!found) {
        return absl::AbortedError(absl::StrCat("codebook ", version, ": clip ", clip_id,
                                               " no longer exists; re-quantize and retry"));
      }
      std::int64_t window_count = windows->ColumnInt64(0);
      windows->Reset();
      MOTIONQ_RETURN_IF_ERROR(ValidateQuantization(
          q, window_count, absl::StrCat("codebook ", version, ", clip ", clip_id)));
      MOTIONQ_RETURN_IF_ERROR(upsert->BindInt64(1, clip_id)
                                  .BindInt64(2, version)
                                  .BindBlob(3, internal::EncodeRuns(q.runs))
                                  .BindBlob(4, internal::EncodeHistogram(q.histogram))
                                  .Run());
      upsert->Reset();
    }
    {
      MOTIONQ_ASSIGN_OR_RETURN(
          ScopedStatement missing,
          db.Prepare("SELECT count(*) FROM clips WHERE NOT EXISTS (SELECT 1 FROM quantizations "
                     "AS q WHERE q.clip_id = clips.id AND q.codebook_version = ?)"));
      MOTIONQ_ASSIGN_OR_RETURN(bool has_row, missing->BindInt64(1, version).Step());
      std::int64_t unquantized = has_row ? missing->ColumnInt64(0) : 0;
      if (unquantized > 0) {
        return absl::AbortedError(
            absl::StrCat("codebook ", version, ": ", unquantized,
                         " clip(s) have no quantization under it (uploaded meanwhile?); "
                         "re-quantize every clip and retry"));
      }
    }
    {
      MOTIONQ_ASSIGN_OR_RETURN(
          ScopedStatement activate,
          db.Prepare("INSERT INTO active_codebook (singleton, version) VALUES (1, ?) "
                     "ON CONFLICT (singleton) DO UPDATE SET version = excluded.version"));
      MOTIONQ_RETURN_IF_ERROR(activate->BindInt64(1, version).Run());
    }
    return transaction.Commit();
  });
}

// --- Bulk reads ---

absl::Status MotionStore::ForEachFeatures(
    const std::function<absl::Status(std::int64_t clip_id, const FeatureMatrix&)>& fn) {
  return impl_->Read([&](Connection& db) -> absl::Status {
    MOTIONQ_ASSIGN_OR_RETURN(Transaction transaction,
                             Transaction::Begin(db, Transaction::Kind::kRead));
    {
      MOTIONQ_ASSIGN_OR_RETURN(
          ScopedStatement select,
          db.Prepare("SELECT clip_id, features FROM clip_features ORDER BY clip_id"));
      while (true) {
        MOTIONQ_ASSIGN_OR_RETURN(bool has_row, select->Step());
        if (!has_row) break;
        MOTIONQ_ASSIGN_OR_RETURN(FeatureMatrix features,
                                 internal::DecodeFeatures(select->ColumnBlob(1)));
        MOTIONQ_RETURN_IF_ERROR(fn(select->ColumnInt64(0), features));
      }
    }
    return transaction.Commit();
  });
}

absl::StatusOr<ActiveIndex> MotionStore::LoadActiveIndex() {
  return impl_->Read([&](Connection& db) -> absl::StatusOr<ActiveIndex> {
    MOTIONQ_ASSIGN_OR_RETURN(Transaction transaction,
                             Transaction::Begin(db, Transaction::Kind::kRead));
    ActiveIndex index;
    MOTIONQ_ASSIGN_OR_RETURN(std::optional<std::int64_t> active, ActiveVersion(db));
    if (!active.has_value()) {
      MOTIONQ_RETURN_IF_ERROR(transaction.Commit());
      return index;
    }
    index.codebook_version = *active;
    {
      MOTIONQ_ASSIGN_OR_RETURN(std::int64_t clip_count,
                               db.QueryInt64("SELECT count(*) FROM clips"));
      index.clips.reserve(static_cast<std::size_t>(clip_count));
      MOTIONQ_ASSIGN_OR_RETURN(
          ScopedStatement select,
          // CROSS JOIN keeps clips as the outer loop: one sequential scan of clips plus one
          // primary-key probe into quantizations per clip, and rows already in id order.
          db.Prepare(
              absl::StrCat("SELECT ", kClipColumns,
                           ", q.histogram, q.runs FROM clips CROSS JOIN quantizations AS q ON "
                           "q.clip_id = clips.id AND q.codebook_version = ? "
                           "ORDER BY clips.id")));
      select->BindInt64(1, *active);
      while (true) {
        MOTIONQ_ASSIGN_OR_RETURN(bool has_row, select->Step());
        if (!has_row) break;
        IndexedClip& clip = index.clips.emplace_back();
        clip.clip = ReadClipRow(*select);
        MOTIONQ_ASSIGN_OR_RETURN(clip.quantization.histogram,
                                 internal::DecodeHistogram(select->ColumnBlob(kClipColumnCount)));
        MOTIONQ_ASSIGN_OR_RETURN(clip.quantization.runs,
                                 internal::DecodeRuns(select->ColumnBlob(kClipColumnCount + 1)));
      }
    }
    MOTIONQ_RETURN_IF_ERROR(
        AttachTags(db, index.clips, [](IndexedClip& c) -> ClipRecord& { return c.clip; }));
    MOTIONQ_RETURN_IF_ERROR(transaction.Commit());
    return index;
  });
}

namespace {

// The figures of StoreStats, inside the caller's read transaction.
absl::StatusOr<StoreStats> ReadStats(Connection& db) {
  StoreStats stats;
  MOTIONQ_ASSIGN_OR_RETURN(
      ScopedStatement select,
      db.Prepare("SELECT (SELECT count(*) FROM skeletons), count(*), "
                 "coalesce(sum(frame_count), 0), coalesce(sum(window_count), 0), "
                 "(SELECT count(*) FROM codebooks), "
                 "coalesce((SELECT version FROM active_codebook), 0), "
                 "(SELECT max(version) FROM motionq_schema) FROM clips"));
  MOTIONQ_ASSIGN_OR_RETURN(bool has_row, select->Step());
  if (!has_row) return absl::InternalError("stats query returned no row");
  stats.skeleton_count = select->ColumnInt64(0);
  stats.clip_count = select->ColumnInt64(1);
  stats.frame_count = select->ColumnInt64(2);
  stats.window_count = select->ColumnInt64(3);
  stats.codebook_count = select->ColumnInt64(4);
  stats.active_codebook_version = select->ColumnInt64(5);
  stats.schema_version = static_cast<int>(select->ColumnInt64(6));
  MOTIONQ_ASSIGN_OR_RETURN(std::int64_t page_count, db.QueryInt64("PRAGMA page_count"));
  MOTIONQ_ASSIGN_OR_RETURN(std::int64_t page_size, db.QueryInt64("PRAGMA page_size"));
  stats.file_size_bytes = page_count * page_size;
  return stats;
}

// Removes a snapshot's temporary file (and a journal SQLite may have left) unless released.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::string path) : path_(std::move(path)) {}
  ~TemporaryFile() {
    if (path_.empty()) return;
    ::unlink(path_.c_str());
    ::unlink((path_ + "-journal").c_str());
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Pages per backup step (4 MiB at the default 4 KiB page): keep_going runs this often.
constexpr int kSnapshotPagesPerStep = 1024;

}  // namespace

absl::StatusOr<StoreStats> MotionStore::GetStats() {
  return impl_->Read([&](Connection& db) -> absl::StatusOr<StoreStats> {
    MOTIONQ_ASSIGN_OR_RETURN(Transaction transaction,
                             Transaction::Begin(db, Transaction::Kind::kRead));
    MOTIONQ_ASSIGN_OR_RETURN(StoreStats stats, ReadStats(db));
    MOTIONQ_RETURN_IF_ERROR(transaction.Commit());
    return stats;
  });
}

absl::StatusOr<std::unique_ptr<DatabaseSnapshot>> MotionStore::Snapshot(
    const std::function<absl::Status()>& keep_going) {
  std::string name = impl_->path() + ".snapshot-XXXXXX";
  const int created = ::mkstemp(name.data());
  if (created < 0) {
    return absl::ErrnoToStatus(
        errno, absl::StrCat("cannot create a snapshot file beside ", impl_->path()));
  }
  ::close(created);
  TemporaryFile file(std::move(name));
  MOTIONQ_ASSIGN_OR_RETURN(
      StoreStats stats, impl_->Read([&](Connection& db) -> absl::StatusOr<StoreStats> {
        MOTIONQ_ASSIGN_OR_RETURN(Transaction transaction,
                                 Transaction::Begin(db, Transaction::Kind::kRead));
        // The first read fixes the snapshot that the copy then reuses.
        MOTIONQ_ASSIGN_OR_RETURN(StoreStats stats, ReadStats(db));
        MOTIONQ_ASSIGN_OR_RETURN(std::unique_ptr<Connection> copy,
                                 Connection::Open(file.path(), Connection::Mode::kReadWriteCreate,
                                                  impl_->options().busy_timeout_ms));
        // A scratch file: no journal and no fsync; the reader of the
        // snapshot makes its own copy durable.
        MOTIONQ_RETURN_IF_ERROR(
            copy->Execute("PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF"));
        MOTIONQ_RETURN_IF_ERROR(db.CopyTo(*copy, kSnapshotPagesPerStep, keep_going));
        MOTIONQ_RETURN_IF_ERROR(transaction.Commit());
        return stats;
      }));
  const int fd = ::open(file.path().c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return absl::ErrnoToStatus(errno, absl::StrCat("cannot open the snapshot ", file.path()));
  }
  struct stat status;
  if (::fstat(fd, &status) != 0) {
    const int error = errno;
    ::close(fd);
    return absl::ErrnoToStatus(error, absl::StrCat("cannot stat the snapshot ", file.path()));
  }
  return std::make_unique<DatabaseSnapshot>(fd, static_cast<std::int64_t>(status.st_size),
                                            std::move(stats));
}

absl::Status MotionStore::CheckIntegrity() {
  return impl_->Read([&](Connection& db) -> absl::Status {
    MOTIONQ_ASSIGN_OR_RETURN(ScopedStatement check, db.Prepare("PRAGMA integrity_check(10)"));
    std::string findings;
    while (true) {
      MOTIONQ_ASSIGN_OR_RETURN(bool has_row, check->Step());
      if (!has_row) break;
      if (check->ColumnText(0) == "ok") continue;
      absl::StrAppend(&findings, findings.empty() ? "" : "; ", std::string(check->ColumnText(0)));
    }
    if (!findings.empty()) {
      return absl::DataLossError(absl::StrCat("integrity check failed: ", findings));
    }
    return absl::OkStatus();
  });
}

}  // namespace motionq::storage
