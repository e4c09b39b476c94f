#include "storage/internal/schema.h"

#include <array>
#include <string_view>

#include "absl/strings/str_cat.h"
#include "util/status.h"

namespace motionq::storage::internal {
namespace {

// kMigrations[i] takes the schema from version i to version i + 1.
constexpr std::array<std::string_view, 3> kMigrations = {
    // v1: the tables.
    R"sql(
CREATE TABLE skeletons (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  asf_text TEXT NOT NULL,
  content_hash TEXT NOT NULL UNIQUE,
  channel_layout TEXT NOT NULL,
  created_at_unix_ms INTEGER NOT NULL
) STRICT;
CREATE TABLE clips (
  id INTEGER PRIMARY KEY AUTOINCREMENT,  -- never reused: a deleted clip's id stays dead
  skeleton_id INTEGER NOT NULL REFERENCES skeletons(id),
  name TEXT NOT NULL,
  subject TEXT NOT NULL,
  label TEXT NOT NULL,
  fps REAL NOT NULL,
  frame_count INTEGER NOT NULL,
  content_hash TEXT NOT NULL,
  created_at_unix_ms INTEGER NOT NULL,
  window_count INTEGER NOT NULL,
  window_seconds REAL NOT NULL,
  stride_seconds REAL NOT NULL,
  has_raw_amc INTEGER NOT NULL,
  UNIQUE (skeleton_id, name, content_hash)
) STRICT;
CREATE TABLE clip_tags (
  clip_id INTEGER NOT NULL REFERENCES clips(id) ON DELETE CASCADE,
  key TEXT NOT NULL,
  value TEXT NOT NULL,
  PRIMARY KEY (clip_id, key)
) STRICT, WITHOUT ROWID;
CREATE TABLE clip_raw_amc (
  clip_id INTEGER PRIMARY KEY REFERENCES clips(id) ON DELETE CASCADE,
  size INTEGER NOT NULL,
  zlib BLOB NOT NULL
) STRICT;
CREATE TABLE clip_features (
  clip_id INTEGER PRIMARY KEY REFERENCES clips(id) ON DELETE CASCADE,
  features BLOB NOT NULL
) STRICT;
CREATE TABLE codebooks (
  version INTEGER PRIMARY KEY,
  created_at_unix_ms INTEGER NOT NULL,
  model BLOB NOT NULL
) STRICT;
CREATE TABLE active_codebook (
  singleton INTEGER PRIMARY KEY CHECK (singleton = 1),
  version INTEGER NOT NULL REFERENCES codebooks(version)
) STRICT;
CREATE TABLE quantizations (
  clip_id INTEGER NOT NULL REFERENCES clips(id) ON DELETE CASCADE,
  codebook_version INTEGER NOT NULL REFERENCES codebooks(version),
  runs BLOB NOT NULL,
  histogram BLOB NOT NULL,
  PRIMARY KEY (clip_id, codebook_version)
) STRICT, WITHOUT ROWID;
)sql",
    // v2: indexes for filtered listing and for loading one codebook version's histograms.
    R"sql(
CREATE INDEX clips_by_label ON clips (label);
CREATE INDEX clips_by_subject ON clips (subject);
CREATE INDEX clip_tags_by_pair ON clip_tags (key, value);
CREATE INDEX quantizations_by_version ON quantizations (codebook_version, clip_id);
)sql",
    // v3: raw AMC rows name their codec; earlier rows are zlib, new ones zstd.
    R"sql(
ALTER TABLE clip_raw_amc RENAME COLUMN zlib TO compressed;
ALTER TABLE clip_raw_amc ADD COLUMN codec TEXT NOT NULL DEFAULT 'zlib';
)sql",
};

}  // namespace

int LatestSchemaVersion() { return static_cast<int>(kMigrations.size()); }

absl::StatusOr<int> ReadSchemaVersion(Connection& connection) {
  // The first read of the file: a non-SQLite file fails here, before anything is written.
  MOTIONQ_ASSIGN_OR_RETURN(std::int64_t objects,
                           connection.QueryInt64("SELECT count(*) FROM sqlite_schema"));
  if (objects == 0) return 0;
  MOTIONQ_ASSIGN_OR_RETURN(
      std::int64_t has_schema_table,
      connection.QueryInt64(
          "SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = 'motionq_schema'"));
  if (has_schema_table == 0) {
    return absl::FailedPreconditionError(
        absl::StrCat(connection.path(),
                     ": a SQLite database that is not a motionq database (no "
                     "motionq_schema table); refusing to modify it"));
  }
  MOTIONQ_ASSIGN_OR_RETURN(std::int64_t version,
                           connection.QueryInt64("SELECT max(version) FROM motionq_schema"));
  return static_cast<int>(version);
}

absl::Status MigrateTo(Connection& connection, int target_version) {
  if (target_version < 0 || target_version > LatestSchemaVersion()) {
    return absl::InvalidArgumentError(absl::StrCat("no schema version ", target_version));
  }
  // Each step re-reads the version inside its write transaction, so two processes opening
  // the same file at once cannot both apply a migration.
  while (true) {
    MOTIONQ_ASSIGN_OR_RETURN(Transaction transaction,
                             Transaction::Begin(connection, Transaction::Kind::kWrite));
    MOTIONQ_ASSIGN_OR_RETURN(int version, ReadSchemaVersion(connection));
    if (version > target_version) {
      return absl::FailedPreconditionError(absl::StrCat(
          connection.path(), ": database schema version ", version, " is newer than version ",
          target_version, " this binary supports; upgrade motionq"));
    }
    if (version == target_version) return transaction.Commit();
    if (version == 0) {
      MOTIONQ_RETURN_IF_ERROR(
          connection.Execute("CREATE TABLE motionq_schema (version INTEGER NOT NULL) STRICT"));
    }
    MOTIONQ_RETURN_IF_ERROR(connection.Execute(kMigrations[version]));
    MOTIONQ_ASSIGN_OR_RETURN(ScopedStatement bump,
                             connection.Prepare("INSERT INTO motionq_schema (version) VALUES (?)"));
    MOTIONQ_RETURN_IF_ERROR(bump->BindInt64(1, version + 1).Run());
    MOTIONQ_RETURN_IF_ERROR(transaction.Commit());
  }
}

}  // namespace motionq::storage::internal
