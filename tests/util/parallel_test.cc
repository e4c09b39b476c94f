#include "util/parallel.h"

#include <gtest/gtest.h>
#include <sched.h>

#include <atomic>
#include <future>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

namespace motionq {
namespace {

TEST(ParallelForTest, EveryIndexRunsExactlyOnce) {
  for (int threads : {1, 2, 7}) {
    std::vector<std::atomic<int>> runs(1000);
    ParallelFor(runs.size(), threads, [&](std::size_t i) { ++runs[i]; });
    for (std::size_t i = 0; i < runs.size(); ++i) ASSERT_EQ(runs[i], 1) << i << " " << threads;
  }
}

TEST(ParallelForTest, UsesNoMoreThreadsThanAskedOrThanThereIsWork) {
  std::mutex mutex;
  std::set<std::thread::id> seen;
  ParallelFor(3, 16, [&](std::size_t) {
    std::lock_guard<std::mutex> lock(mutex);
    seen.insert(std::this_thread::get_id());
  });
  EXPECT_LE(seen.size(), 3u);

  seen.clear();
  ParallelFor(50, 1, [&](std::size_t) {
    std::lock_guard<std::mutex> lock(mutex);
    seen.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(seen, std::set<std::thread::id>{std::this_thread::get_id()});
}

TEST(ParallelForTest, NoWorkCallsNothing) {
  int calls = 0;
  ParallelFor(0, 4, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(WorkerPoolTest, EveryPartRunsOnceForCallersAtOnce) {
  WorkerPool pool(2);
  std::vector<std::thread> callers;
  std::vector<std::vector<std::atomic<int>>> runs(4);
  for (auto& caller_runs : runs) caller_runs = std::vector<std::atomic<int>>(50);
  for (std::size_t c = 0; c < runs.size(); ++c) {
    callers.emplace_back([&, c] {
      for (int round = 0; round < 100; ++round) {
        pool.Run(static_cast<int>(runs[c].size()), [&](int part) { ++runs[c][part]; });
      }
    });
  }
  for (std::thread& caller : callers) caller.join();
  for (const auto& caller_runs : runs) {
    for (const std::atomic<int>& count : caller_runs) ASSERT_EQ(count, 100);
  }
}

// A helper busy with another caller's part does not hold this caller up: the caller runs the
// part itself.
TEST(WorkerPoolTest, PartsNoHelperTakesRunOnTheCaller) {
  WorkerPool pool(1);
  std::promise<void> helper_inside, release;
  std::shared_future<void> inside = helper_inside.get_future().share();
  std::shared_future<void> released = release.get_future().share();
  std::thread other([&] {
    const std::thread::id other_id = std::this_thread::get_id();
    // The other caller's part waits for the helper to take the second one.
    pool.Run(2, [&](int) {
      if (std::this_thread::get_id() == other_id) {
        inside.wait();
      } else {
        helper_inside.set_value();
        released.wait();
      }
    });
  });
  inside.wait();
  std::set<std::thread::id> seen;
  pool.Run(3, [&](int) { seen.insert(std::this_thread::get_id()); });
  EXPECT_EQ(seen, std::set<std::thread::id>{std::this_thread::get_id()});
  release.set_value();
  other.join();
}

TEST(UsableCoresTest, AtLeastOneAndNoMoreThanTheMachineHas) {
  EXPECT_GE(UsableCores(), 1);
  const unsigned machine = std::thread::hardware_concurrency();
  if (machine > 0) {
    EXPECT_LE(UsableCores(), static_cast<int>(machine));
  }
}

// A CPU set (taskset, a container's cpuset) is what counts, not the machine's cores.
TEST(UsableCoresTest, FollowsTheCpuAffinity) {
  cpu_set_t before;
  ASSERT_EQ(sched_getaffinity(0, sizeof before, &before), 0);
  int first = 0;
  while (!CPU_ISSET(first, &before)) ++first;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);
  EXPECT_EQ(UsableCores(), 1);
  ASSERT_EQ(sched_setaffinity(0, sizeof before, &before), 0);
  EXPECT_EQ(UsableCores(), CPU_COUNT(&before));
}

TEST(WorkerPoolTest, WithoutHelpersTheCallerRunsEveryPart) {
  WorkerPool pool(0);
  std::vector<int> order;
  pool.Run(5, [&](int part) { order.push_back(part); });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

}  // namespace
}  // namespace motionq
