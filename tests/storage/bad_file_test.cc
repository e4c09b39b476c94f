// A file that is not a motionq database must be refused with a clear error and left intact.
#include <filesystem>
#include <random>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "storage/internal/sqlite.h"
#include "storage/motion_store.h"
#include "tests/storage/store_test_util.h"

namespace motionq::storage {
namespace {

using ::testing::HasSubstr;
using testing::ReadFileOrFail;
using testing::TempDir;
using testing::WriteFileOrFail;

std::string RandomBytes(std::size_t size, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::string bytes(size, '\0');
  for (char& byte : bytes) byte = static_cast<char>(rng());
  return bytes;
}

// Builds a real store with a few clips and closes it; returns the file size.
std::size_t MakeStoreWithClips(const std::string& path) {
  auto store = MotionStore::Open(path);
  EXPECT_TRUE(store.ok()) << store.status();
  auto skeleton = (*store)->PutSkeleton(testing::MakeSkeleton("s"));
  EXPECT_TRUE(skeleton.ok());
  for (std::uint32_t seed = 0; seed < 8; ++seed) {
    testing::TestClip clip =
        testing::MakeTestClip("c" + std::to_string(seed), skeleton->id, seed, 400, 64);
    EXPECT_TRUE((*store)->PutClip(clip.ToNewClip()).ok());
  }
  store->reset();  // closing checkpoints the WAL into the main file
  return std::filesystem::file_size(path);
}

void ExpectRefusedAndUntouched(const std::string& path, absl::StatusCode code,
                               const std::string& message) {
  const std::string before = ReadFileOrFail(path);
  auto store = MotionStore::Open(path);
  EXPECT_EQ(store.status().code(), code) << store.status();
  EXPECT_THAT(store.status().message(), HasSubstr(path));
  EXPECT_THAT(store.status().message(), HasSubstr(message));
  EXPECT_EQ(ReadFileOrFail(path), before) << "the refused file was modified";
}

TEST(BadFileTest, RefusesATextFile) {
  TempDir dir;
  const std::string path = dir.File("notes.txt");
  std::string text;
  for (int i = 0; i < 200; ++i) text += "this is a patient note, not a database\n";
  WriteFileOrFail(path, text);
  ExpectRefusedAndUntouched(path, absl::StatusCode::kFailedPrecondition, "not a database");
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
}

TEST(BadFileTest, RefusesRandomBytesBehindTheSqliteMagic) {
  TempDir dir;
  const std::string path = dir.File("fake.db");
  WriteFileOrFail(path, std::string("SQLite format 3\0", 16) + RandomBytes(8192, 1));
  const std::string before = ReadFileOrFail(path);
  auto store = MotionStore::Open(path);
  ASSERT_FALSE(store.ok());
  EXPECT_THAT(store.status().code(),
              ::testing::AnyOf(absl::StatusCode::kFailedPrecondition, absl::StatusCode::kDataLoss));
  EXPECT_THAT(store.status().message(), HasSubstr(path));
  EXPECT_EQ(ReadFileOrFail(path), before);
}

TEST(BadFileTest, RefusesADatabaseWithADamagedSchemaPage) {
  TempDir dir;
  const std::string path = dir.File("motion.db");
  MakeStoreWithClips(path);
  std::string bytes = ReadFileOrFail(path);
  // Page 1 holds the 100-byte file header, then the root of sqlite_schema.
  bytes.replace(100, 3000, RandomBytes(3000, 2));
  WriteFileOrFail(path, bytes);
  ExpectRefusedAndUntouched(path, absl::StatusCode::kDataLoss, "malformed");
}

TEST(BadFileTest, DamagedDataPagesFailTheIntegrityCheckWithoutBeingRewritten) {
  TempDir dir;
  const std::string path = dir.File("motion.db");
  std::size_t size = MakeStoreWithClips(path);
  ASSERT_GT(size, 100'000u);
  std::string bytes = ReadFileOrFail(path);
  bytes.replace(size / 2, 16384, RandomBytes(16384, 3));
  WriteFileOrFail(path, bytes);
  {
    auto store = MotionStore::Open(path);
    ASSERT_TRUE(store.ok()) << store.status();  // the schema pages are intact
    absl::Status integrity = (*store)->CheckIntegrity();
    EXPECT_EQ(integrity.code(), absl::StatusCode::kDataLoss) << integrity;
  }
  EXPECT_EQ(ReadFileOrFail(path), bytes);
}

TEST(BadFileTest, RefusesSomeoneElsesSqliteDatabase) {
  TempDir dir;
  const std::string path = dir.File("other.db");
  {
    auto db = internal::Connection::Open(path, internal::Connection::Mode::kReadWriteCreate, 0);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE((*db)
                    ->Execute("CREATE TABLE patients (id INTEGER PRIMARY KEY, name TEXT);"
                              "INSERT INTO patients VALUES (1, 'x')")
                    .ok());
  }
  ExpectRefusedAndUntouched(path, absl::StatusCode::kFailedPrecondition, "not a motionq database");
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
}

TEST(BadFileTest, RefusesADirectory) {
  TempDir dir;
  auto store = MotionStore::Open(dir.path().string());
  EXPECT_FALSE(store.ok());
  EXPECT_THAT(store.status().message(), HasSubstr(dir.path().string()));
}

}  // namespace
}  // namespace motionq::storage
