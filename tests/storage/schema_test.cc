#include "storage/internal/schema.h"

#include <zlib.h>

#include <filesystem>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "storage/internal/sqlite.h"
#include "storage/motion_store.h"
#include "tests/storage/store_test_util.h"

namespace motionq::storage {
namespace {

using internal::Connection;
using ::testing::HasSubstr;
using testing::TempDir;

std::unique_ptr<Connection> RawConnection(const std::string& path) {
  auto connection = Connection::Open(path, Connection::Mode::kReadWriteCreate, 5000);
  EXPECT_TRUE(connection.ok()) << connection.status();
  return connection.ok() ? std::move(*connection) : nullptr;
}

constexpr std::string_view kOldAmc = ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 1 2 3 4 5 6\n";

// Rows written with the v1 table layout, the oldest any later version must carry forward; its
// raw AMC is a zlib stream, as versions 1 and 2 stored it.
void SeedV1Rows(Connection& db) {
  ASSERT_TRUE(db.Execute(R"sql(
    INSERT INTO skeletons VALUES (1, 'old', ':name old', 'hash-old', 'root:tx', 1000);
    INSERT INTO clips VALUES (1, 1, 'old_clip', 'subj', 'walk', 120.0, 75, 'clip-hash', 2000,
                              2, 0.5, 0.125, 1);
    INSERT INTO clip_tags VALUES (1, 'site', 'clinic');
    INSERT INTO clip_features VALUES (1, zeroblob(48));
  )sql")
                  .ok());
  uLongf size = compressBound(kOldAmc.size());
  std::string zlib(size, '\0');
  ASSERT_EQ(compress2(reinterpret_cast<Bytef*>(zlib.data()), &size,
                      reinterpret_cast<const Bytef*>(kOldAmc.data()), kOldAmc.size(), 1),
            Z_OK);
  zlib.resize(size);
  auto insert = db.Prepare("INSERT INTO clip_raw_amc (clip_id, size, zlib) VALUES (1, ?, ?)");
  ASSERT_TRUE(insert.ok());
  ASSERT_TRUE((*insert)->BindInt64(1, kOldAmc.size()).BindBlob(2, zlib).Run().ok());
}

TEST(SchemaTest, OpensANewFileAndAnEmptyFileAtTheLatestVersion) {
  TempDir dir;
  testing::WriteFileOrFail(dir.File("empty.db"), "");
  for (const std::string& path : {dir.File("absent.db"), dir.File("empty.db")}) {
    auto store = MotionStore::Open(path);
    ASSERT_TRUE(store.ok()) << store.status();
    auto stats = (*store)->GetStats();
    ASSERT_TRUE(stats.ok());
    EXPECT_EQ(stats->schema_version, MotionStore::LatestSchemaVersion());
  }
}

TEST(SchemaTest, MigratesFromEveryEarlierVersion) {
  ASSERT_GE(internal::LatestSchemaVersion(), 2) << "keep at least one real migration step";
  for (int from = 0; from < internal::LatestSchemaVersion(); ++from) {
    SCOPED_TRACE("from schema version " + std::to_string(from));
    TempDir dir;
    const std::string path = dir.File("motion.db");
    {
      auto db = RawConnection(path);
      ASSERT_NE(db, nullptr);
      ASSERT_TRUE(internal::MigrateTo(*db, from).ok());
      auto version = internal::ReadSchemaVersion(*db);
      ASSERT_TRUE(version.ok());
      EXPECT_EQ(*version, from);
      if (from >= 1) SeedV1Rows(*db);
    }
    auto store = MotionStore::Open(path);
    ASSERT_TRUE(store.ok()) << store.status();
    auto stats = (*store)->GetStats();
    ASSERT_TRUE(stats.ok());
    EXPECT_EQ(stats->schema_version, MotionStore::LatestSchemaVersion());

    if (from >= 1) {
      auto clip = (*store)->GetClip(1);
      ASSERT_TRUE(clip.ok()) << clip.status();
      EXPECT_EQ(clip->metadata.name, "old_clip");
      EXPECT_EQ(clip->metadata.tags.size(), 1u);
      auto features = (*store)->GetFeatures(1);
      ASSERT_TRUE(features.ok());
      EXPECT_EQ(features->rows(), 2);
      auto raw = (*store)->GetRawAmc(1);
      ASSERT_TRUE(raw.ok()) << raw.status();
      EXPECT_EQ(*raw, kOldAmc);
    }
    // The migrated file takes new writes and serves filtered listings.
    auto skeleton = (*store)->PutSkeleton(testing::MakeSkeleton("new"));
    ASSERT_TRUE(skeleton.ok()) << skeleton.status();
    testing::TestClip clip = testing::MakeTestClip("new_clip", skeleton->id, 2);
    ASSERT_TRUE((*store)->PutClip(clip.ToNewClip()).ok());
    ClipFilter walks;
    walks.label = "walk";
    auto page = (*store)->ListClips(walks, 0, 10);
    ASSERT_TRUE(page.ok());
    EXPECT_EQ(page->clips.size(), from >= 1 ? 2u : 1u);

    // Every version's objects exist: v2's indexes and v3's raw AMC columns.
    auto db = RawConnection(path);
    ASSERT_NE(db, nullptr);
    auto indexes = db->QueryInt64(
        "SELECT count(*) FROM sqlite_schema WHERE type = 'index' AND name IN ('clips_by_label', "
        "'clips_by_subject', 'clip_tags_by_pair', 'quantizations_by_version')");
    ASSERT_TRUE(indexes.ok());
    EXPECT_EQ(*indexes, 4);
    auto raw_columns = db->QueryInt64(
        "SELECT count(*) FROM pragma_table_info('clip_raw_amc') WHERE name IN ('compressed', "
        "'codec')");
    ASSERT_TRUE(raw_columns.ok());
    EXPECT_EQ(*raw_columns, 2);
  }
}

TEST(SchemaTest, ReopeningDoesNotReapplyMigrations) {
  TempDir dir;
  const std::string path = dir.File("motion.db");
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(MotionStore::Open(path).ok());
  EXPECT_EQ(testing::CountRows(path, "motionq_schema"), MotionStore::LatestSchemaVersion());
}

TEST(SchemaTest, RefusesANewerSchemaAndLeavesTheFileAlone) {
  TempDir dir;
  const std::string path = dir.File("motion.db");
  ASSERT_TRUE(MotionStore::Open(path).ok());
  {
    auto db = RawConnection(path);
    ASSERT_NE(db, nullptr);
    ASSERT_TRUE(db->Execute("INSERT INTO motionq_schema VALUES (" +
                            std::to_string(MotionStore::LatestSchemaVersion() + 1) + ")")
                    .ok());
  }
  const std::string before = testing::ReadFileOrFail(path);
  auto store = MotionStore::Open(path);
  EXPECT_EQ(store.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(store.status().message(), HasSubstr("newer"));
  EXPECT_EQ(testing::ReadFileOrFail(path), before);
}

}  // namespace
}  // namespace motionq::storage
