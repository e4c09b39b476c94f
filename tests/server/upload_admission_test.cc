#include "server/upload_admission.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <thread>
#include <vector>

namespace motionq::server {
namespace {

std::chrono::steady_clock::time_point Now() { return std::chrono::steady_clock::now(); }

TEST(UploadAdmissionTest, AdmitsUpToTheLimitAndReleasesOnDestruction) {
  UploadAdmission admission(2);
  std::optional<UploadAdmission::Ticket> first = admission.Admit(Now());
  std::optional<UploadAdmission::Ticket> second = admission.Admit(Now());
  ASSERT_TRUE(first.has_value());
  ASSERT_TRUE(second.has_value());
  EXPECT_FALSE(admission.Admit(Now()).has_value());
  EXPECT_EQ(admission.in_flight(), 2);

  first.reset();
  EXPECT_EQ(admission.in_flight(), 1);
  std::optional<UploadAdmission::Ticket> third = admission.Admit(Now());
  EXPECT_TRUE(third.has_value());
  EXPECT_FALSE(admission.Admit(Now()).has_value());

  // A moved-from ticket releases nothing.
  { UploadAdmission::Ticket moved = std::move(*third); }
  EXPECT_EQ(admission.in_flight(), 1);
}

TEST(UploadAdmissionTest, AWaitingStreamGetsThePlaceThatComesFree) {
  UploadAdmission admission(1);
  std::optional<UploadAdmission::Ticket> held = admission.Admit(Now());
  ASSERT_TRUE(held.has_value());
  const auto start = Now();
  EXPECT_FALSE(admission.Admit(Now() + std::chrono::milliseconds(50)).has_value());
  EXPECT_GE(Now() - start, std::chrono::milliseconds(50));

  std::thread releaser([&] {
    // Once the stream below waits for the place (it holds none, so it cannot get past Admit).
    while (admission.waiting() == 0) std::this_thread::yield();
    held.reset();
  });
  EXPECT_TRUE(admission.Admit(Now() + std::chrono::seconds(30)).has_value());
  releaser.join();
  EXPECT_EQ(admission.in_flight(), 0);
  EXPECT_EQ(admission.waiting(), 0);
}

TEST(UploadAdmissionTest, NeverAdmitsMoreThanTheLimitUnderContention) {
  constexpr int kLimit = 3;
  UploadAdmission admission(kLimit);
  std::atomic<int> holding{0};
  std::atomic<int> most{0};
  std::atomic<int> admitted{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < 20000; ++i) {
        if (auto ticket = admission.Admit(Now())) {
          const int now = ++holding;
          int seen = most.load();
          while (now > seen && !most.compare_exchange_weak(seen, now)) {
          }
          ++admitted;
          --holding;
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_LE(most.load(), kLimit);
  EXPECT_GT(admitted.load(), 0);
  EXPECT_EQ(admission.in_flight(), 0);
}

}  // namespace
}  // namespace motionq::server
