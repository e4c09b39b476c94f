// A BVH of a CMU clip, as a query against the CMU clips in the search index, finds the clip's
// AMC first: the features of the two formats land on the same symbols. Needs the shared CMU data
// (skips without it).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "core/bvh_reader.h"
#include "core/codebook.h"
#include "core/codebook_file.h"
#include "core/feature_layout.h"
#include "core/quantization.h"
#include "core/rig_mapping.h"
#include "search/clip_index.h"

namespace motionq::search {
namespace {

namespace fs = std::filesystem;

FeatureConfig Version(int version) {
  FeatureConfig config;
  config.version = version;
  return config;
}

struct CorpusClip {
  std::string name;
  Motion motion;
  const FeatureLayout* layout = nullptr;
};

TEST(CrossFormatRetrievalTest, CgspeedBvhFindsItsAmcFirstAmongTheCmuClips) {
  const fs::path shared(MOTIONQ_SHARED_DATA_DIR);
  if (!fs::exists(shared / "bvh" / "01_01.bvh") || !fs::is_directory(shared / "cmu")) {
    GTEST_SKIP() << "no shared data in " << shared;
  }
  std::map<std::string, FeatureLayout> layouts;  // by ASF path; node addresses stay put
  std::vector<CorpusClip> clips;
  for (const fs::directory_entry& entry : fs::directory_iterator(shared / "cmu")) {
    if (entry.path().extension() != ".amc") continue;
    const std::string stem = entry.path().stem().string();
    fs::path asf = shared / "cmu" / (stem.substr(0, stem.find('_')) + ".asf");
    if (!fs::exists(asf)) asf = shared / "cmu" / "01.asf";
    absl::StatusOr<Skeleton> skeleton = ReadAsfFile(asf.string());
    ASSERT_TRUE(skeleton.ok()) << skeleton.status();
    auto [layout, inserted] = layouts.try_emplace(asf.string());
    if (inserted) {
      absl::StatusOr<FeatureLayout> made = FeatureLayoutOf(*skeleton);
      ASSERT_TRUE(made.ok()) << made.status();
      layout->second = *std::move(made);
    }
    absl::StatusOr<Motion> motion = ReadAmcFile(entry.path().string(), *skeleton);
    ASSERT_TRUE(motion.ok()) << motion.status();
    clips.push_back({entry.path().filename().string(), *std::move(motion), &layout->second});
  }
  ASSERT_EQ(clips.size(), 151u);

  absl::StatusOr<BvhClip> bvh = ReadBvhFile((shared / "bvh" / "01_01.bvh").string());
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  // cgspeed's first frame is a rest pose the AMC does not have.
  Motion& query_motion = bvh->motion;
  query_motion.values.erase(query_motion.values.begin(),
                            query_motion.values.begin() + query_motion.channel_count);
  absl::StatusOr<BodyPartMap> map = MapBvhJoints(bvh->skeleton);
  ASSERT_TRUE(map.ok()) << map.status();
  absl::StatusOr<FeatureLayout> query_layout = FeatureLayoutOf(bvh->skeleton, *map);
  ASSERT_TRUE(query_layout.ok()) << query_layout.status();

  absl::StatusOr<Codebook> shipped =
      ReadCodebookFile(MOTIONQ_SOURCE_DIR "/data/default_codebook.pb");
  ASSERT_TRUE(shipped.ok()) << shipped.status();
  for (int version : {kChannelValueFeatures, kJointRotationFeatures}) {
    std::vector<FeatureMatrix> features;
    for (const CorpusClip& clip : clips) {
      absl::StatusOr<FeatureMatrix> extracted =
          ExtractFeatures(clip.motion, *clip.layout, Version(version));
      ASSERT_TRUE(extracted.ok()) << clip.name << ": " << extracted.status();
      features.push_back(*std::move(extracted));
    }
    Codebook codebook = *shipped;
    if (version == kJointRotationFeatures) {
      TrainingOptions options;
      options.features = Version(version);
      options.restarts = 1;  // and the corner start: enough for this, and a second faster
      absl::StatusOr<Codebook> trained = Codebook::Train(features, options);
      ASSERT_TRUE(trained.ok()) << trained.status();
      codebook = *std::move(trained);
    }
    std::vector<IndexedClipInfo> indexed;
    for (std::size_t i = 0; i < clips.size(); ++i) {
      IndexedClipInfo info;
      info.clip_id = static_cast<std::int64_t>(i) + 1;
      info.name = clips[i].name;
      info.histogram = QuantizeFeatures(codebook, features[i]).histogram;
      info.features = ToFeaturePoints(codebook.Normalise(features[i]));
      indexed.push_back(std::move(info));
    }
    ClipIndex index;
    index.Reset(1, std::move(indexed));

    absl::StatusOr<FeatureMatrix> query_features =
        ExtractFeatures(query_motion, *query_layout, Version(version));
    ASSERT_TRUE(query_features.ok()) << query_features.status();
    const std::vector<FeaturePoint> points = ToFeaturePoints(codebook.Normalise(*query_features));
    SearchOptions options;
    options.k = 3;
    absl::StatusOr<std::vector<SearchHit>> hits =
        index.Search({QuantizeFeatures(codebook, *query_features).histogram, points, {}}, options);
    ASSERT_TRUE(hits.ok()) << hits.status();
    ASSERT_FALSE(hits->empty());
    EXPECT_EQ(hits->front().clip->name, "01_01.amc") << "feature version " << version;
  }
}

}  // namespace
}  // namespace motionq::search
