// MotionStore's schema: an ordered list of migrations, each taking the database from version
// N-1 to N, and the motionq_schema table recording the version reached.
//
// Migrations only ever get appended; a released one never changes. Each runs in its own
// write transaction together with the version bump, so a crash leaves a whole version.
#ifndef MOTIONQ_STORAGE_INTERNAL_SCHEMA_H_
#define MOTIONQ_STORAGE_INTERNAL_SCHEMA_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "storage/internal/sqlite.h"

namespace motionq::storage::internal {

int LatestSchemaVersion();

// 0 for an empty database; FAILED_PRECONDITION for a SQLite database that holds tables but no
// motionq schema record (someone else's file), or for a file that is not SQLite at all.
absl::StatusOr<int> ReadSchemaVersion(Connection& connection);

// Applies the migrations after the current version up to `target_version` (at most
// LatestSchemaVersion()). FAILED_PRECONDITION if the database is already beyond it.
absl::Status MigrateTo(Connection& connection, int target_version);

}  // namespace motionq::storage::internal

#endif  // MOTIONQ_STORAGE_INTERNAL_SCHEMA_H_
