// Leave-one-out 1-NN predictions on synthetic window features whose nearest neighbours are
// known by construction: three far-apart regions of feature space, two clips in each, the two
// clips of a region with the same windows.
#include "tools/eval_methods.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

namespace motionq::tools {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// 20 windows on a small grid around (centre, centre, centre).
LoadedClip ClipAround(double centre, const std::string& name) {
  LoadedClip clip;
  clip.listing.clip = name;
  clip.features.resize(20, 3);
  for (int i = 0; i < 20; ++i) {
    clip.features.row(i) << centre + 0.1 * (i % 5), centre + 0.1 * (i / 5), centre;
  }
  clip.frame_count = 200;
  return clip;
}

std::vector<LoadedClip> Clips() {
  return {ClipAround(0, "a1"),   ClipAround(0, "a2"),   ClipAround(100, "b1"),
          ClipAround(100, "b2"), ClipAround(200, "c1"), ClipAround(200, "c2")};
}

// Regions 0 and 100 hold one category each; region 200 one clip of each, so each of those
// two takes the other's category.
const std::vector<int> kTruth = {0, 0, 1, 1, 1, 0};

TEST(EvalMethodsTest, EachClipTakesTheCategoryOfItsNearestOtherClip) {
  const std::vector<LoadedClip> clips = Clips();
  for (Method method : {Method::kKMeans3, Method::kLvq}) {
    SCOPED_TRACE(MethodName(method));
    EvalSettings settings;
    settings.method = method;
    absl::StatusOr<std::vector<int>> predicted =
        LeaveOneOutPredictions(clips, kTruth, clips, kTruth, settings, 1);
    ASSERT_TRUE(predicted.ok()) << predicted.status();
    EXPECT_THAT(*predicted, ElementsAre(0, 0, 1, 1, 0, 1));
  }
}

TEST(EvalMethodsTest, NeedsTwoClipsAndATrainingSet) {
  const std::vector<LoadedClip> clips = Clips();
  const std::vector<LoadedClip> one = {clips[0]};
  EvalSettings settings;
  settings.method = Method::kKMeans3;
  EXPECT_EQ(LeaveOneOutPredictions(one, {0}, clips, kTruth, settings, 1).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(LeaveOneOutPredictions(clips, kTruth, {}, {}, settings, 1).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(EvalMethodsTest, LvqNamesATrainingClipWithoutACategory) {
  const std::vector<LoadedClip> clips = Clips();
  EvalSettings settings;
  settings.method = Method::kLvq;
  const absl::Status status =
      LeaveOneOutPredictions(clips, kTruth, clips, {0, 0, 1, -1, 1, 0}, settings, 1).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("b2"));
}

TEST(EvalMethodsTest, MethodNamesRoundTripAndUnknownNamesAreRefused) {
  for (Method method : {Method::kSgmmem, Method::kKMeans62, Method::kKMeans3, Method::kLvq}) {
    absl::StatusOr<Method> parsed = ParseMethod(MethodName(method));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, method);
  }
  const absl::StatusOr<Method> unknown = ParseMethod("knn");
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(unknown.status().message(), HasSubstr("'knn'"));
}

}  // namespace
}  // namespace motionq::tools
