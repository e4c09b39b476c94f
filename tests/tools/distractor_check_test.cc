#include "tools/distractor_check.h"

#include <string>
#include <vector>

#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "core/window_features.h"
#include "gtest/gtest.h"
#include "tests/testing/files.h"

namespace motionq::tools {
namespace {

struct SampleClip {
  std::string name;
  Skeleton skeleton;
  Motion motion;
  FeatureMatrix features;
};

SampleClip LoadSample(const std::string& amc, const std::string& asf) {
  SampleClip clip;
  clip.name = amc;
  auto skeleton = ReadAsfFile(testing::TestDataPath(asf));
  EXPECT_TRUE(skeleton.ok()) << skeleton.status();
  clip.skeleton = *skeleton;
  auto motion = ReadAmcFile(testing::TestDataPath(amc), clip.skeleton);
  EXPECT_TRUE(motion.ok()) << motion.status();
  clip.motion = *motion;
  auto features = ExtractFeatures(clip.motion, clip.skeleton, FeatureConfig());
  EXPECT_TRUE(features.ok()) << features.status();
  clip.features = *features;
  return clip;
}

// The shipped sample clips: three stored once, the other three copied, warped and made noisy
// into 997 distractors. A 60 fps re-recording of each stored clip must find it first.
TEST(DistractorCheckTest, ReRecordingsFindTheirOriginalsAmongAThousandClips) {
  const std::vector<SampleClip> stored = {LoadSample("07_01.amc", "07.asf"),
                                          LoadSample("09_01.amc", "09.asf"),
                                          LoadSample("16_35.amc", "16.asf")};
  const std::vector<SampleClip> copied = {LoadSample("07_02.amc", "07.asf"),
                                          LoadSample("131_07.amc", "131.asf"),
                                          LoadSample("141_01.amc", "07.asf")};
  std::vector<FeatureMatrix> all_features, others;
  std::vector<RealClip> originals;
  for (const SampleClip& clip : stored) {
    originals.push_back({clip.name, &clip.motion, &clip.skeleton, clip.features});
    all_features.push_back(clip.features);
  }
  for (const SampleClip& clip : copied) {
    others.push_back(clip.features);
    all_features.push_back(clip.features);
  }
  auto codebook = Codebook::Train(all_features, TrainingOptions());
  ASSERT_TRUE(codebook.ok()) << codebook.status();

  DistractorOptions options;
  options.database_size = 1000;
  auto outcome = RunDistractorCheck(originals, others, *codebook, options);
  ASSERT_TRUE(outcome.ok()) << outcome.status();
  EXPECT_EQ(outcome->queries, 3);
  EXPECT_EQ(outcome->found, 3);
  EXPECT_EQ(outcome->milliseconds.size(), 3u);
}

TEST(DistractorCheckTest, NeedsClipsToCopyAndTheOriginalsMotion) {
  const SampleClip clip = LoadSample("07_01.amc", "07.asf");
  auto codebook = Codebook::Train({clip.features}, TrainingOptions());
  ASSERT_TRUE(codebook.ok()) << codebook.status();
  EXPECT_EQ(RunDistractorCheck({{clip.name, &clip.motion, &clip.skeleton, clip.features}}, {},
                               *codebook, {})
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
  auto no_motion = RunDistractorCheck({{clip.name, nullptr, &clip.skeleton, clip.features}},
                                      {clip.features}, *codebook, {});
  EXPECT_EQ(no_motion.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(no_motion.status().message().find("07_01.amc has no motion"), std::string::npos)
      << no_motion.status();
}

}  // namespace
}  // namespace motionq::tools
