// Online snapshots: taken while a writer keeps ingesting, they hold every clip committed before
// they began, whole, and open as motion databases; a stopped snapshot leaves no file behind.
#include "storage/database_snapshot.h"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "storage/internal/content_hash.h"
#include "storage/motion_store.h"
#include "tests/storage/store_test_util.h"

namespace motionq::storage {
namespace {

using ::testing::IsEmpty;
using testing::MakeTestClip;
using testing::TestClip;

constexpr int kAmcKib = 128;

struct Fixture : testing::ActiveStore {
  TestClip Clip(int n, int amc_kib = kAmcKib) const {
    TestClip clip = MakeTestClip("clip" + std::to_string(n), skeleton_id, n, 40, amc_kib);
    clip.QuantizeUnder(version, n);
    return clip;
  }
};

// Files in `dir` other than the database and its WAL and shared-memory files.
std::vector<std::string> StrayFiles(const std::string& dir) {
  std::vector<std::string> stray;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name != "motion.db" && name != "motion.db-wal" && name != "motion.db-shm" &&
        name != "copy.db" && name != "copy.db-wal" && name != "copy.db-shm") {
      stray.push_back(name);
    }
  }
  return stray;
}

// Reads the snapshot out into `path` and checks the digest it reports against the file's.
void WriteOut(DatabaseSnapshot& snapshot, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  std::vector<char> buffer(64 * 1024);
  std::int64_t total = 0;
  while (true) {
    auto n = snapshot.Read(buffer.data(), buffer.size());
    ASSERT_TRUE(n.ok()) << n.status();
    if (*n == 0) break;
    out.write(buffer.data(), static_cast<std::streamsize>(*n));
    total += static_cast<std::int64_t>(*n);
  }
  out.close();
  EXPECT_EQ(total, snapshot.size_bytes());
  auto digest = snapshot.FinishSha256();
  ASSERT_TRUE(digest.ok()) << digest.status();
  EXPECT_EQ(*digest, internal::Sha256Hex(testing::ReadFileOrFail(path)));
}

TEST(DatabaseSnapshotTest, TakenDuringIngestHoldsEveryEarlierClipWhole) {
  Fixture f;
  std::atomic<bool> stop{false};
  std::atomic<int> committed{0};
  std::thread writer([&] {
    for (int n = 0; !stop; ++n) {
      auto put = f.store->PutClip(f.Clip(n).ToNewClip());
      ASSERT_TRUE(put.ok()) << put.status();
      committed = n + 1;
    }
  });
  while (committed < 10) std::this_thread::yield();
  const int acknowledged = committed;
  auto snapshot = f.store->Snapshot([] { return absl::OkStatus(); });
  ASSERT_TRUE(snapshot.ok()) << snapshot.status();
  // Unlinked once open: nothing of it is left beside the database, even while it is read.
  EXPECT_THAT(StrayFiles(f.dir.path()), IsEmpty());
  const std::string copy_path = f.dir.File("copy.db");
  WriteOut(**snapshot, copy_path);
  while (committed < acknowledged + 5) std::this_thread::yield();  // writes went on
  stop = true;
  writer.join();

  const std::int64_t held = (*snapshot)->stats().clip_count;
  EXPECT_GE(held, acknowledged);
  EXPECT_LT(held, committed.load());
  auto copy = MotionStore::Open(copy_path);
  ASSERT_TRUE(copy.ok()) << copy.status();
  EXPECT_TRUE((*copy)->CheckIntegrity().ok());
  auto stats = (*copy)->GetStats();
  ASSERT_TRUE(stats.ok()) << stats.status();
  EXPECT_EQ(stats->clip_count, held);
  EXPECT_EQ(stats->active_codebook_version, f.version);
  EXPECT_EQ(stats->skeleton_count, 1);
  auto page = (*copy)->ListClips({}, 0, 1000);
  ASSERT_TRUE(page.ok()) << page.status();
  ASSERT_EQ(static_cast<std::int64_t>(page->clips.size()), held);
  for (int n = 0; n < held; ++n) {
    const ClipRecord& record = page->clips[n];
    const TestClip expected = f.Clip(n);
    SCOPED_TRACE(record.metadata.name);
    EXPECT_EQ(record.metadata.name, expected.metadata.name);
    auto raw = (*copy)->GetRawAmc(record.id);
    ASSERT_TRUE(raw.ok()) << raw.status();
    EXPECT_EQ(*raw, expected.amc);
    auto features = (*copy)->GetFeatures(record.id);
    ASSERT_TRUE(features.ok()) << features.status();
    EXPECT_EQ(*features, expected.features);
    auto quantization = (*copy)->GetQuantization(record.id, f.version);
    ASSERT_TRUE(quantization.ok()) << quantization.status();
    EXPECT_EQ(quantization->runs, expected.quantization->runs);
  }
}

TEST(DatabaseSnapshotTest, StoppedSnapshotReturnsTheReasonAndLeavesNoFile) {
  Fixture f;
  // Enough pages (about 10 MiB) for the copy to take several steps.
  for (int n = 0; n < 24; ++n) ASSERT_TRUE(f.store->PutClip(f.Clip(n, 1024).ToNewClip()).ok());
  int steps = 0;
  auto snapshot = f.store->Snapshot([&] {
    return ++steps < 2 ? absl::OkStatus() : absl::CancelledError("the client went away");
  });
  EXPECT_EQ(snapshot.status().code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(snapshot.status().message(), "the client went away");
  EXPECT_EQ(steps, 2);
  EXPECT_THAT(StrayFiles(f.dir.path()), IsEmpty());
  // The store is unharmed and keeps working.
  EXPECT_TRUE(f.store->CheckIntegrity().ok());
  EXPECT_TRUE(f.store->PutClip(f.Clip(24).ToNewClip()).ok());
  EXPECT_EQ(f.store->GetStats()->clip_count, 25);
}

}  // namespace
}  // namespace motionq::storage
