// Readers keep reading, on consistent snapshots, while one writer ingests.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "gtest/gtest.h"
#include "storage/motion_store.h"
#include "tests/storage/store_test_util.h"

namespace motionq::storage {
namespace {

using testing::MakeTestClip;
using testing::TestClip;

struct Fixture : testing::ActiveStore {
  absl::Status Ingest(int n) {
    TestClip clip = MakeTestClip("clip" + std::to_string(n), skeleton_id, n, 120, 32);
    clip.QuantizeUnder(version, n);
    return store->PutClip(clip.ToNewClip()).status();
  }
};

TEST(ConcurrencyTest, ReadersSeeGrowingConsistentSnapshotsDuringIngest) {
  Fixture f;
  constexpr int kClips = 60;
  std::atomic<bool> writing{true};
  std::atomic<int> written{0};
  std::thread writer([&] {
    for (int n = 0; n < kClips; ++n) {
      absl::Status status = f.Ingest(n);
      EXPECT_TRUE(status.ok()) << status;
      written = n + 1;
    }
    writing = false;
  });

  std::atomic<int> reads_during_ingest{0};
  std::atomic<int> partial_views{0};  // snapshots strictly between empty and complete
  auto reader = [&] {
    std::int64_t last_count = 0;
    while (writing) {
      auto index = f.store->LoadActiveIndex();
      ASSERT_TRUE(index.ok()) << index.status();
      const auto count = static_cast<std::int64_t>(index->clips.size());
      EXPECT_GE(count, last_count) << "a committed clip disappeared";
      last_count = count;
      for (const IndexedClip& clip : index->clips) {
        // Every visible clip is whole: its tags and features are there too.
        EXPECT_EQ(clip.clip.metadata.tags.size(), 2u);
        EXPECT_EQ(clip.clip.window_count, 120);
      }
      if (!index->clips.empty()) {
        auto features = f.store->GetFeatures(index->clips.back().clip.id);
        ASSERT_TRUE(features.ok()) << features.status();
        EXPECT_EQ(features->rows(), 120);
      }
      auto page = f.store->ListClips({}, 0, 1000);
      ASSERT_TRUE(page.ok()) << page.status();
      EXPECT_GE(static_cast<std::int64_t>(page->clips.size()), count);
      if (writing) {
        ++reads_during_ingest;
        if (count > 0 && count < kClips) ++partial_views;
      }
    }
  };
  std::thread reader1(reader), reader2(reader);
  writer.join();
  reader1.join();
  reader2.join();

  EXPECT_EQ(written, kClips);
  EXPECT_GT(reads_during_ingest, 0);
  EXPECT_GT(partial_views, 0) << "readers never overlapped the ingest";
  auto stats = f.store->GetStats();
  ASSERT_TRUE(stats.ok());
  EXPECT_EQ(stats->clip_count, kClips);
}

TEST(ConcurrencyTest, ALongReadNeitherBlocksTheWriterNorSeesItsCommits) {
  Fixture f;
  for (int n = 0; n < 3; ++n) ASSERT_TRUE(f.Ingest(n).ok());

  std::mutex mutex;
  std::condition_variable changed;
  int committed_during_read = 0;
  bool reading = false;
  std::thread writer([&] {
    {
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait(lock, [&] { return reading; });
    }
    for (int n = 3; n < 8; ++n) {
      absl::Status status = f.Ingest(n);
      EXPECT_TRUE(status.ok()) << status;
      std::lock_guard<std::mutex> lock(mutex);
      ++committed_during_read;
      changed.notify_all();
    }
  });

  int visited = 0;
  absl::Status scan = f.store->ForEachFeatures([&](std::int64_t, const FeatureMatrix&) {
    if (visited++ == 0) {
      // Hold the read snapshot open until the writer has committed all five clips.
      std::unique_lock<std::mutex> lock(mutex);
      reading = true;
      changed.notify_all();
      bool done = changed.wait_for(lock, std::chrono::seconds(30),
                                   [&] { return committed_during_read == 5; });
      EXPECT_TRUE(done) << "the writer was blocked by an open read";
    }
    return absl::OkStatus();
  });
  writer.join();
  ASSERT_TRUE(scan.ok()) << scan;
  EXPECT_EQ(visited, 3) << "the read saw commits made after it started";
  EXPECT_EQ(f.store->GetStats()->clip_count, 8);
}

TEST(ConcurrencyTest, TwoStoresOnOneFileSerializeTheirWrites) {
  Fixture f;
  auto second = MotionStore::Open(f.dir.File("motion.db"));
  ASSERT_TRUE(second.ok()) << second.status();
  std::thread other([&] {
    for (int n = 100; n < 120; ++n) {
      TestClip clip = MakeTestClip("clip" + std::to_string(n), f.skeleton_id, n, 30, 8);
      clip.QuantizeUnder(f.version, n);
      absl::Status status = (*second)->PutClip(clip.ToNewClip()).status();
      EXPECT_TRUE(status.ok()) << status;
    }
  });
  for (int n = 0; n < 20; ++n) EXPECT_TRUE(f.Ingest(n).ok());
  other.join();
  EXPECT_EQ(f.store->GetStats()->clip_count, 40);
  EXPECT_TRUE(f.store->CheckIntegrity().ok());
}

}  // namespace
}  // namespace motionq::storage
