#include "core/amc_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "tests/core/acclaim_test_util.h"

namespace motionq {
namespace {

using ::motionq::testing::kTinyAsf;
using ::motionq::testing::ShippedClips;
using ::motionq::testing::TestDataPath;

TEST(AmcWriterTest, ShippedClipsRoundTripExactly) {
  for (const auto& clip : ShippedClips()) {
    SCOPED_TRACE(clip.amc);
    absl::StatusOr<Skeleton> skeleton = ReadAsfFile(TestDataPath(clip.asf));
    ASSERT_TRUE(skeleton.ok()) << skeleton.status();
    absl::StatusOr<Motion> original = ReadAmcFile(TestDataPath(clip.amc), *skeleton);
    ASSERT_TRUE(original.ok()) << original.status();
    absl::StatusOr<Motion> reread = ParseAmc(WriteAmc(*original, *skeleton), *skeleton);
    ASSERT_TRUE(reread.ok()) << reread.status();
    EXPECT_EQ(reread->values, original->values);
    EXPECT_EQ(reread->angle_unit, original->angle_unit);
  }
}

TEST(AmcWriterTest, ArbitraryDoublesRoundTripExactly) {
  absl::StatusOr<Skeleton> skeleton = ParseAsf(kTinyAsf);
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  Motion motion;
  motion.channel_count = skeleton->channel_count();
  motion.angle_unit = AngleUnit::kRadians;
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> uniform(-1e3, 1e3);
  for (int i = 0; i < 50 * motion.channel_count; ++i) motion.values.push_back(uniform(random));
  // Values whose text forms are easy to get wrong.
  const double extremes[] = {0.0,
                             -0.0,
                             1e-300,
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::max(),
                             0.1,
                             1.0 / 3.0};
  std::copy(std::begin(extremes), std::end(extremes), motion.values.begin());

  const std::string text = WriteAmc(motion, *skeleton);
  EXPECT_NE(text.find(":RADIANS\n"), std::string::npos);
  absl::StatusOr<Motion> reread = ParseAmc(text, *skeleton);
  ASSERT_TRUE(reread.ok()) << reread.status();
  EXPECT_EQ(reread->angle_unit, AngleUnit::kRadians);
  ASSERT_EQ(reread->values.size(), motion.values.size());
  for (std::size_t i = 0; i < motion.values.size(); ++i) {
    ASSERT_EQ(reread->values[i], motion.values[i]) << "value " << i;
    ASSERT_EQ(std::signbit(reread->values[i]), std::signbit(motion.values[i])) << "value " << i;
  }
}

TEST(AmcWriterTest, WritesTheAcclaimLayout) {
  absl::StatusOr<Skeleton> skeleton = ParseAsf(kTinyAsf);
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  Motion motion;
  motion.channel_count = 10;
  for (int v = 1; v <= 10; ++v) motion.values.push_back(v + 0.5);
  EXPECT_EQ(WriteAmc(motion, *skeleton),
            "# written by motionq\n:FULLY-SPECIFIED\n:DEGREES\n1\n"
            "root 1.5 2.5 3.5 4.5 5.5 6.5\nlfemur 7.5 8.5 9.5\nltibia 10.5\n");
}

TEST(AmcWriterTest, MismatchedChannelCountWritesNothing) {
  absl::StatusOr<Skeleton> skeleton = ParseAsf(kTinyAsf);
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  Motion motion;
  motion.channel_count = 9;
  motion.values.assign(9, 1.0);
  EXPECT_EQ(WriteAmc(motion, *skeleton), "");
}

}  // namespace
}  // namespace motionq
