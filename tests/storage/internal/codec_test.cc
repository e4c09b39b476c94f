#include "storage/internal/codec.h"

#include "gtest/gtest.h"

namespace motionq::storage::internal {
namespace {

TEST(CodecTest, FeaturesRoundTripBitExactly) {
  FeatureMatrix features(4, 3);
  features << 0.1, 2.5e-300, -3, 1e300, 0, 7, 1.0 / 3, 2, 3, 4, 5, 6;
  std::string blob = EncodeFeatures(features);
  EXPECT_EQ(blob.size(), 4u * 24);
  auto decoded = DecodeFeatures(blob);
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(*decoded, features);
  EXPECT_EQ(DecodeFeatures(blob.substr(1)).status().code(), absl::StatusCode::kDataLoss);
  auto empty = DecodeFeatures("");
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(empty->rows(), 0);
}

TEST(CodecTest, RunsRoundTripAndRejectUnknownSymbols) {
  std::vector<SymbolRun> runs = {{Symbol::kNull, 3}, {Symbol::kTAL, 70000}, {Symbol::kAL, 1}};
  std::string blob = EncodeRuns(runs);
  EXPECT_EQ(blob.size(), 15u);
  auto decoded = DecodeRuns(blob);
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(*decoded, runs);
  blob[5] = 8;  // the second run's symbol byte
  EXPECT_EQ(DecodeRuns(blob).status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(DecodeRuns(blob.substr(0, 7)).status().code(), absl::StatusCode::kDataLoss);
}

TEST(CodecTest, HistogramRoundTripsAndChecksSize) {
  Histogram histogram = {0.5, 0.25, 0.125, 0.0625, 0.03125, 0.015625, 0.0078125, 0.0078125};
  auto decoded = DecodeHistogram(EncodeHistogram(histogram));
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(*decoded, histogram);
  EXPECT_EQ(DecodeHistogram(std::string(63, '\0')).status().code(), absl::StatusCode::kDataLoss);
}

}  // namespace
}  // namespace motionq::storage::internal
