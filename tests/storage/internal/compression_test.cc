#include "storage/internal/compression.h"

#include "gtest/gtest.h"

namespace motionq::storage::internal {
namespace {

TEST(CompressionTest, RoundTripsAndShrinksText) {
  std::string text;
  for (int i = 0; i < 2000; ++i) text += "lfemur -12.5 3.25 " + std::to_string(i % 97) + "\n";
  for (int level : {1, 6, 9}) {
    auto compressed = ZlibCompress(text, level);
    ASSERT_TRUE(compressed.ok());
    EXPECT_LT(compressed->size(), text.size() / 4) << "level " << level;
    auto restored = ZlibDecompress(*compressed, text.size());
    ASSERT_TRUE(restored.ok()) << restored.status();
    EXPECT_EQ(*restored, text);
  }
}

TEST(CompressionTest, EmptyInputRoundTrips) {
  auto compressed = ZlibCompress("", 6);
  ASSERT_TRUE(compressed.ok());
  auto restored = ZlibDecompress(*compressed, 0);
  ASSERT_TRUE(restored.ok()) << restored.status();
  EXPECT_EQ(*restored, "");
}

TEST(CompressionTest, DamagedOrMisSizedDataIsDataLoss) {
  auto compressed = ZlibCompress("some AMC text some AMC text some AMC text", 6);
  ASSERT_TRUE(compressed.ok());
  EXPECT_EQ(ZlibDecompress(*compressed, 10).status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(ZlibDecompress(*compressed, 100).status().code(), absl::StatusCode::kDataLoss);
  std::string damaged = *compressed;
  damaged[damaged.size() / 2] ^= 0x5a;
  EXPECT_EQ(ZlibDecompress(damaged, 41).status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(ZlibCompress("x", 0).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace motionq::storage::internal
