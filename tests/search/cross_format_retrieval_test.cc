// A BVH of a CMU clip, as a query against the CMU clips in the search index, finds the clip's
// AMC first: the features of the two formats land on the same symbols. Needs the shared CMU data
// (skips without it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "core/bvh_reader.h"
#include "core/bvh_writer.h"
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
  const Skeleton* skeleton = nullptr;
  const FeatureLayout* layout = nullptr;
};

// The CMU clips of the shared data, in name order, with their skeletons and layouts.
struct Corpus {
  std::map<std::string, std::pair<Skeleton, FeatureLayout>> skeletons;  // by ASF path
  std::vector<CorpusClip> clips;
};

void ReadCorpus(const fs::path& folder, Corpus& corpus) {
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() == ".amc") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    const std::string stem = file.stem().string();
    fs::path asf = folder / (stem.substr(0, stem.find('_')) + ".asf");
    if (!fs::exists(asf)) asf = folder / "01.asf";
    auto [skeleton, inserted] = corpus.skeletons.try_emplace(asf.string());
    if (inserted) {
      absl::StatusOr<Skeleton> read = ReadAsfFile(asf.string());
      ASSERT_TRUE(read.ok()) << read.status();
      absl::StatusOr<FeatureLayout> layout = FeatureLayoutOf(*read);
      ASSERT_TRUE(layout.ok()) << layout.status();
      skeleton->second = {*std::move(read), *std::move(layout)};
    }
    absl::StatusOr<Motion> motion = ReadAmcFile(file.string(), skeleton->second.first);
    ASSERT_TRUE(motion.ok()) << motion.status();
    corpus.clips.push_back({file.filename().string(), *std::move(motion), &skeleton->second.first,
                            &skeleton->second.second});
  }
}

// The clips under `codebook` (version 1 features), ids 1, 2, ... in corpus order.
void IndexCorpus(const Corpus& corpus, const Codebook& codebook, ClipIndex& index) {
  std::vector<IndexedClipInfo> indexed;
  for (std::size_t i = 0; i < corpus.clips.size(); ++i) {
    const CorpusClip& clip = corpus.clips[i];
    absl::StatusOr<FeatureMatrix> features = ExtractFeatures(clip.motion, *clip.layout, {});
    ASSERT_TRUE(features.ok()) << clip.name << ": " << features.status();
    IndexedClipInfo info;
    info.clip_id = static_cast<std::int64_t>(i) + 1;
    info.name = clip.name;
    info.histogram = QuantizeFeatures(codebook, *features).histogram;
    info.features = ToFeaturePoints(codebook.Normalise(*features));
    indexed.push_back(std::move(info));
  }
  index.Reset(1, std::move(indexed));
}

// motionq's own BVH of every 7th CMU clip (20 clips, across subjects and motions), written and
// read back, as a query: its AMC comes first.
TEST(CrossFormatRetrievalTest, ExportedBvhOfCmuClipsFindTheirAmcFirst) {
  const fs::path shared(MOTIONQ_SHARED_DATA_DIR);
  if (!fs::is_directory(shared / "cmu")) GTEST_SKIP() << "no shared data in " << shared;
  Corpus corpus;
  ReadCorpus(shared / "cmu", corpus);
  ASSERT_EQ(corpus.clips.size(), 151u);
  absl::StatusOr<Codebook> codebook =
      ReadCodebookFile(MOTIONQ_SOURCE_DIR "/data/default_codebook.pb");
  ASSERT_TRUE(codebook.ok()) << codebook.status();
  ClipIndex index;
  IndexCorpus(corpus, *codebook, index);
  int queries = 0;
  int found_first = 0;
  for (std::size_t i = 0; i < corpus.clips.size() && queries < 20; i += 7, ++queries) {
    const CorpusClip& clip = corpus.clips[i];
    absl::StatusOr<BvhClip> converted = BvhOfAcclaim(*clip.skeleton, clip.motion);
    ASSERT_TRUE(converted.ok()) << clip.name << ": " << converted.status();
    absl::StatusOr<std::string> text = WriteBvh(converted->skeleton, converted->motion);
    ASSERT_TRUE(text.ok()) << text.status();
    absl::StatusOr<BvhClip> bvh = ParseBvh(*text);
    ASSERT_TRUE(bvh.ok()) << bvh.status();
    absl::StatusOr<BodyPartMap> map = MapBvhJoints(bvh->skeleton);
    ASSERT_TRUE(map.ok()) << map.status();
    absl::StatusOr<FeatureLayout> layout = FeatureLayoutOf(bvh->skeleton, *map);
    ASSERT_TRUE(layout.ok()) << layout.status();
    absl::StatusOr<FeatureMatrix> features = ExtractFeatures(bvh->motion, *layout, {});
    ASSERT_TRUE(features.ok()) << features.status();
    const std::vector<FeaturePoint> points = ToFeaturePoints(codebook->Normalise(*features));
    SearchOptions options;
    options.k = 1;
    absl::StatusOr<std::vector<SearchHit>> hits =
        index.Search({QuantizeFeatures(*codebook, *features).histogram, points, {}}, options);
    ASSERT_TRUE(hits.ok()) << hits.status();
    ASSERT_FALSE(hits->empty());
    EXPECT_EQ(hits->front().clip->name, clip.name);
    if (hits->front().clip->name == clip.name) ++found_first;
  }
  EXPECT_EQ(queries, 20);
  std::printf("exported BVH queries finding their AMC first: %d of %d\n", found_first, queries);
}

TEST(CrossFormatRetrievalTest, CgspeedBvhFindsItsAmcFirstAmongTheCmuClips) {
  const fs::path shared(MOTIONQ_SHARED_DATA_DIR);
  if (!fs::exists(shared / "bvh" / "01_01.bvh") || !fs::is_directory(shared / "cmu")) {
    GTEST_SKIP() << "no shared data in " << shared;
  }
  Corpus corpus;
  ReadCorpus(shared / "cmu", corpus);
  std::vector<CorpusClip>& clips = corpus.clips;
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
