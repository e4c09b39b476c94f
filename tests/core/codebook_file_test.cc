#include "core/codebook_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "core/amc_reader.h"
#include "core/quantization.h"
#include "tests/core/semantic_training_set.h"

namespace motionq {
namespace {

using ::testing::HasSubstr;

class CodebookFileTest : public ::testing::Test {
 protected:
  Skeleton skeleton_ = testing::CmuSkeleton();
  Codebook codebook_ = testing::CubeCodebook(skeleton_);
};

TEST_F(CodebookFileTest, BytesAndFileRoundTrip) {
  const std::string bytes = CodebookToBytes(codebook_);
  absl::StatusOr<Codebook> back = CodebookFromBytes(bytes);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(CodebookToBytes(*back), bytes);

  const std::string path = ::testing::TempDir() + "/codebook_file_test.pb";
  ASSERT_TRUE(WriteCodebookFile(path, codebook_).ok());
  absl::StatusOr<Codebook> read = ReadCodebookFile(path);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(CodebookToBytes(*read), bytes);
  const FeatureMatrix features = *ExtractFeatures(
      testing::OscillatingMotion(skeleton_, 4, 120, {1, 9, 20}, 2), skeleton_, read->features());
  EXPECT_EQ(read->Quantize(features), codebook_.Quantize(features));
  std::filesystem::remove(path);
}

// Codebooks written before feature versions were recorded read as version 1 (channel values);
// a version 2 codebook keeps its version.
TEST_F(CodebookFileTest, FeatureVersionRoundTripsAndDefaultsToChannelValues) {
  v1::Codebook proto = codebook_.ToProto();
  EXPECT_EQ(proto.features().version(), 1u);
  proto.mutable_features()->clear_version();
  absl::StatusOr<Codebook> old = CodebookFromBytes(proto.SerializeAsString());
  ASSERT_TRUE(old.ok()) << old.status();
  EXPECT_EQ(old->features().version, kChannelValueFeatures);
  proto.mutable_features()->set_version(2);
  absl::StatusOr<Codebook> rotations = CodebookFromBytes(proto.SerializeAsString());
  ASSERT_TRUE(rotations.ok()) << rotations.status();
  EXPECT_EQ(rotations->features().version, kJointRotationFeatures);
  EXPECT_EQ(rotations->ToProto().features().version(), 2u);
}

TEST_F(CodebookFileTest, MissingFileIsNotFound) {
  absl::StatusOr<Codebook> missing = ReadCodebookFile("/nonexistent/codebook.pb");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.status().message(), HasSubstr("/nonexistent/codebook.pb"));
}

TEST_F(CodebookFileTest, GarbageAndTruncatedBytesAreRejected) {
  EXPECT_EQ(CodebookFromBytes("this is not a protobuf").status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(CodebookFromBytes("").ok());  // an empty message has no components
  const std::string bytes = CodebookToBytes(codebook_);
  for (size_t length : {size_t{1}, bytes.size() / 2, bytes.size() - 1}) {
    EXPECT_FALSE(CodebookFromBytes(bytes.substr(0, length)).ok()) << length;
  }
}

// Each corruption of a valid proto must be rejected with a message naming the problem.
TEST_F(CodebookFileTest, InvalidModelsAreRejected) {
  const std::vector<std::pair<std::string, std::function<void(v1::Codebook&)>>> corruptions = {
      {"format_version", [](v1::Codebook& c) { c.set_format_version(2); }},
      {"8 components", [](v1::Codebook& c) { c.mutable_components()->RemoveLast(); }},
      {"used twice", [](v1::Codebook& c) { c.mutable_components(1)->set_label(v1::SYMBOL_NULL); }},
      {"label",
       [](v1::Codebook& c) { c.mutable_components(2)->set_label(static_cast<v1::Symbol>(9)); }},
      {"not finite", [](v1::Codebook& c) { c.mutable_components(3)->set_mean(1, std::nan("")); }},
      {"mean values", [](v1::Codebook& c) { c.mutable_components(3)->add_mean(1); }},
      {"variance", [](v1::Codebook& c) { c.set_variance(0, -1); }},
      {"variance", [](v1::Codebook& c) { c.set_variance(2, 0); }},
      {"3 variances", [](v1::Codebook& c) { c.add_variance(1); }},
      {"weights sum", [](v1::Codebook& c) { c.mutable_components(0)->set_weight(0.9); }},
      {"weight", [](v1::Codebook& c) { c.mutable_components(0)->set_weight(-0.1); }},
      {"scale", [](v1::Codebook& c) { c.mutable_normalisation()->set_scale(1, 0); }},
      {"offset",
       [](v1::Codebook& c) {
         c.mutable_normalisation()->set_offset(0, std::numeric_limits<double>::infinity());
       }},
      {"log_epsilon", [](v1::Codebook& c) { c.mutable_normalisation()->set_log_epsilon(0); }},
      {"normalisation kind",
       [](v1::Codebook& c) {
         c.mutable_normalisation()->set_kind(v1::NORMALISATION_KIND_UNSPECIFIED);
       }},
      {"feature variant",
       [](v1::Codebook& c) { c.mutable_features()->set_variant(v1::FEATURE_VARIANT_UNSPECIFIED); }},
      {"window", [](v1::Codebook& c) { c.mutable_features()->set_window_seconds(0); }},
      {"stride", [](v1::Codebook& c) { c.mutable_features()->set_stride_seconds(std::nan("")); }},
      {"covariance", [](v1::Codebook& c) { c.set_covariance(v1::COVARIANCE_KIND_UNSPECIFIED); }},
      {"feature version 3 is newer than this build",
       [](v1::Codebook& c) { c.mutable_features()->set_version(3); }},
  };
  for (const auto& [expected, corrupt] : corruptions) {
    v1::Codebook proto = codebook_.ToProto();
    corrupt(proto);
    absl::StatusOr<Codebook> parsed = CodebookFromBytes(proto.SerializeAsString());
    EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument) << expected;
    EXPECT_THAT(parsed.status().message(), HasSubstr(expected));
  }
}

TEST(DefaultCodebookTest, ShippedCodebookLoadsAndQuantizesARealClip) {
  absl::StatusOr<Codebook> codebook =
      ReadCodebookFile(MOTIONQ_SOURCE_DIR "/data/default_codebook.pb");
  ASSERT_TRUE(codebook.ok()) << codebook.status();
  EXPECT_GT(codebook->summary().clip_count, 100);
  EXPECT_EQ(codebook->features(), FeatureConfig{});
  const Skeleton skeleton = testing::CmuSkeleton();
  absl::StatusOr<Motion> walk = ReadAmcFile(MOTIONQ_TEST_DATA_DIR "/07_01.amc", skeleton);
  ASSERT_TRUE(walk.ok()) << walk.status();
  absl::StatusOr<QuantizedClip> clip = QuantizeMotion(*codebook, *walk, skeleton);
  ASSERT_TRUE(clip.ok()) << clip.status();
  double total = 0;
  for (double bin : clip->histogram) total += bin;
  EXPECT_NEAR(total, 1.0, 1e-12);
  // A walk moves arms and legs: the symbols with legs active dominate.
  const double legs = clip->histogram[static_cast<int>(Symbol::kL)] +
                      clip->histogram[static_cast<int>(Symbol::kTL)] +
                      clip->histogram[static_cast<int>(Symbol::kAL)] +
                      clip->histogram[static_cast<int>(Symbol::kTAL)];
  EXPECT_GT(legs, 0.8);
}

}  // namespace
}  // namespace motionq
