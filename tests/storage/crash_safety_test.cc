// A writer process killed with SIGKILL mid-write must leave a database that opens, passes
// PRAGMA integrity_check, and holds every acknowledged clip whole and no partial one.
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>

#include "gtest/gtest.h"
#include "storage/motion_store.h"
#include "tests/storage/store_test_util.h"

namespace motionq::storage {
namespace {

using testing::MakeTestClip;
using testing::TempDir;
using testing::TestClip;

constexpr std::int64_t kSkeletonId = 1;
constexpr std::int64_t kCodebookVersion = 1;

// Clip number `n` of a run; its name alone determines its content.
TestClip PlannedClip(int n, int windows) {
  TestClip clip = MakeTestClip("clip-" + std::to_string(n) + "-w" + std::to_string(windows),
                               kSkeletonId, static_cast<std::uint32_t>(n), windows, 256);
  clip.QuantizeUnder(kCodebookVersion, n);
  return clip;
}

void PrepareStore(const std::string& path) {
  auto store = MotionStore::Open(path);
  ASSERT_TRUE(store.ok()) << store.status();
  auto skeleton = (*store)->PutSkeleton(testing::MakeSkeleton("s"));
  ASSERT_TRUE(skeleton.ok());
  ASSERT_EQ(skeleton->id, kSkeletonId);
  auto version = (*store)->AddCodebook("codebook");
  ASSERT_TRUE(version.ok());
  ASSERT_TRUE((*store)->ActivateCodebook(*version, {}).ok());
}

// Forks a writer that stores clip sizes `windows[0]`, `windows[1]`, ... in order, writing one
// byte to the returned pipe after each acknowledged PutClip, then idles until killed.
pid_t StartWriter(const std::string& path, const std::vector<int>& windows, int* ack_fd) {
  int fds[2];
  EXPECT_EQ(pipe(fds), 0);
  pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    auto store = MotionStore::Open(path);
    if (!store.ok()) _exit(3);
    for (std::size_t n = 0; n < windows.size(); ++n) {
      TestClip clip = PlannedClip(static_cast<int>(n), windows[n]);
      if (!(*store)->PutClip(clip.ToNewClip()).ok()) _exit(4);
      char ack = 1;
      if (write(fds[1], &ack, 1) != 1) _exit(5);
    }
    while (true) pause();
  }
  close(fds[1]);
  *ack_fd = fds[0];
  return pid;
}

void Kill(pid_t pid) {
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "writer exited on its own with " << WEXITSTATUS(status);
}

std::int64_t FileSize(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0 ? info.st_size : 0;
}

// Waits until the file at `path` (which exists) holds at least `size` bytes, woken by each write
// to it; false if `timeout` passes first.
bool WaitForFileSize(const std::string& path, std::int64_t size,
                     std::chrono::milliseconds timeout) {
  const int fd = inotify_init1(IN_CLOEXEC | IN_NONBLOCK);
  EXPECT_GE(fd, 0);
  EXPECT_GE(inotify_add_watch(fd, path.c_str(), IN_MODIFY), 0) << path;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool reached = false;
  // The size is checked after the watch is in place, so no write goes unseen.
  while (!(reached = FileSize(path) >= size)) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd modified{fd, POLLIN, 0};
    if (left.count() <= 0 || poll(&modified, 1, static_cast<int>(left.count())) != 1) break;
    char events[4096];
    while (read(fd, events, sizeof events) > 0) {
    }
  }
  close(fd);
  return reached;
}

// Opens the killed writer's file and checks it: returns how many clips it holds, each of
// which must be whole and byte-exact.
int VerifyAfterCrash(const std::string& path, const std::vector<int>& windows) {
  auto store = MotionStore::Open(path);
  EXPECT_TRUE(store.ok()) << store.status();
  if (!store.ok()) return -1;
  absl::Status integrity = (*store)->CheckIntegrity();
  EXPECT_TRUE(integrity.ok()) << integrity;

  auto page = (*store)->ListClips({}, 0, 1000);
  EXPECT_TRUE(page.ok()) << page.status();
  if (!page.ok()) return -1;
  const int present = static_cast<int>(page->clips.size());
  for (int n = 0; n < present; ++n) {
    const ClipRecord& record = page->clips[n];
    TestClip expected = PlannedClip(n, windows[n]);
    EXPECT_EQ(record.metadata.name, expected.metadata.name) << "clips stored out of order";
    EXPECT_EQ(record.metadata.tags, expected.metadata.tags);
    auto features = (*store)->GetFeatures(record.id);
    EXPECT_TRUE(features.ok() && *features == expected.features) << record.metadata.name;
    auto raw = (*store)->GetRawAmc(record.id);
    EXPECT_TRUE(raw.ok() && *raw == expected.amc) << record.metadata.name;
    auto quantization = (*store)->GetQuantization(record.id, kCodebookVersion);
    EXPECT_TRUE(quantization.ok() && quantization->runs == expected.quantization->runs)
        << record.metadata.name;
  }
  // No orphan rows of a half-written clip anywhere.
  for (const char* table : {"clip_features", "clip_raw_amc", "quantizations"}) {
    EXPECT_EQ(testing::CountRows(path, table), present) << table;
  }
  EXPECT_EQ(testing::CountRows(path, "clip_tags"), 2 * present);
  return present;
}

int ReadAcks(int fd) {
  int acks = 0;
  char byte;
  while (read(fd, &byte, 1) == 1) ++acks;  // the writer is dead: read until EOF
  return acks;
}

// Kill while the WAL is growing with a large clip's frames, i.e. inside its transaction.
TEST(CrashSafetyTest, KillDuringALargeClipKeepsEarlierClipsAndNoneOfTheLargeOne) {
  constexpr int kLargeWindows = 400'000;  // ~9.6 MB of features
  const std::vector<int> windows = {50, kLargeWindows};
  int interrupted = 0;
  for (int round = 0; round < 4; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    TempDir dir;
    const std::string path = dir.File("motion.db");
    PrepareStore(path);
    int ack_fd = -1;
    pid_t pid = StartWriter(path, windows, &ack_fd);
    char byte;
    ASSERT_EQ(read(ack_fd, &byte, 1), 1) << "the small clip was never acknowledged";
    const std::int64_t wal_at_ack = FileSize(path + "-wal");
    // Somewhere between 10% and 70% of the large clip's bytes.
    const std::int64_t threshold = wal_at_ack + (kLargeWindows * 24) * (1 + 2 * round) / 10;
    EXPECT_TRUE(WaitForFileSize(path + "-wal", threshold, std::chrono::seconds(20)));
    Kill(pid);
    const int acks = 1 + ReadAcks(ack_fd);
    close(ack_fd);
    const int present = VerifyAfterCrash(path, windows);
    EXPECT_GE(present, acks) << "an acknowledged clip was lost";
    EXPECT_LE(present, 2);
    if (present == 1) ++interrupted;
  }
  // The kill must really have landed inside the large write at least once.
  EXPECT_GT(interrupted, 0);
}

// Kill at different points of a stream of uploads: right after the writer acknowledged clip
// 1, 4, 7, ..., i.e. while it writes the next one.
TEST(CrashSafetyTest, KillMidStreamLeavesOnlyWholeClips) {
  const std::vector<int> windows(200, 5'000);
  for (int round = 0; round < 5; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    TempDir dir;
    const std::string path = dir.File("motion.db");
    PrepareStore(path);
    int ack_fd = -1;
    pid_t pid = StartWriter(path, windows, &ack_fd);
    const int acks_before_kill = 1 + 3 * round;
    char byte;
    for (int n = 0; n < acks_before_kill; ++n) ASSERT_EQ(read(ack_fd, &byte, 1), 1);
    Kill(pid);
    const int acks = acks_before_kill + ReadAcks(ack_fd);
    close(ack_fd);
    const int present = VerifyAfterCrash(path, windows);
    EXPECT_GE(present, acks) << "an acknowledged clip was lost";
    EXPECT_LE(present, acks + 1) << "more clips than the writer could have committed";
  }
}

}  // namespace
}  // namespace motionq::storage
