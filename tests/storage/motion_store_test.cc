#include "storage/motion_store.h"

#include <map>
#include <set>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/storage/store_test_util.h"

namespace motionq::storage {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::MakeQuantization;
using testing::MakeSkeleton;
using testing::MakeTestClip;
using ::testing::Pair;
using testing::TempDir;
using testing::TestClip;

std::unique_ptr<MotionStore> OpenOrDie(const std::string& path, StoreOptions options = {}) {
  auto store = MotionStore::Open(path, options);
  EXPECT_TRUE(store.ok()) << store.status();
  return store.ok() ? std::move(*store) : nullptr;
}

std::int64_t AddSkeleton(MotionStore& store, const std::string& name) {
  auto put = store.PutSkeleton(MakeSkeleton(name));
  EXPECT_TRUE(put.ok()) << put.status();
  return put.ok() ? put->id : 0;
}

std::int64_t AddClip(MotionStore& store, const TestClip& clip) {
  auto put = store.PutClip(clip.ToNewClip());
  EXPECT_TRUE(put.ok()) << put.status();
  EXPECT_FALSE(put.ok() && put->already_existed);
  return put.ok() ? put->id : 0;
}

TEST(MotionStoreTest, WritesSurviveCloseAndReopen) {
  TempDir dir;
  const std::string path = dir.File("motion.db");
  TestClip clip = MakeTestClip("07_01", 0, 7, /*windows=*/125, /*amc_kib=*/64);
  std::int64_t skeleton_id = 0, clip_id = 0, version = 0;
  {
    auto store = OpenOrDie(path);
    ASSERT_NE(store, nullptr);
    skeleton_id = AddSkeleton(*store, "07");
    clip.metadata.skeleton_id = skeleton_id;
    auto added = store->AddCodebook("codebook-bytes-v1");
    ASSERT_TRUE(added.ok()) << added.status();
    version = *added;
    ASSERT_TRUE(store->ActivateCodebook(version, {}).ok());
    clip.QuantizeUnder(version, 3);
    clip_id = AddClip(*store, clip);
  }
  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);

  auto skeleton = store->GetSkeleton(skeleton_id);
  ASSERT_TRUE(skeleton.ok()) << skeleton.status();
  EXPECT_EQ(skeleton->name, "07");
  EXPECT_EQ(skeleton->asf_text, MakeSkeleton("07").asf_text);
  EXPECT_EQ(skeleton->channel_layout, "root:tx,ty,tz,rx,ry,rz;lowerback:rx,ry,rz");
  EXPECT_EQ(skeleton->content_hash.size(), 64u);

  auto record = store->GetClip(clip_id);
  ASSERT_TRUE(record.ok()) << record.status();
  EXPECT_EQ(record->metadata.name, "07_01");
  EXPECT_EQ(record->metadata.subject, clip.metadata.subject);
  EXPECT_EQ(record->metadata.label, clip.metadata.label);
  EXPECT_EQ(record->metadata.tags, clip.metadata.tags);  // already sorted by key
  EXPECT_EQ(record->metadata.fps, 120);
  EXPECT_EQ(record->metadata.frame_count, clip.metadata.frame_count);
  EXPECT_EQ(record->metadata.skeleton_id, skeleton_id);
  EXPECT_EQ(record->window_count, 125);
  EXPECT_EQ(record->window_seconds, 0.5);
  EXPECT_EQ(record->stride_seconds, 0.125);
  EXPECT_TRUE(record->has_raw_amc);
  EXPECT_GT(record->created_at_unix_ms, 1'600'000'000'000);

  auto features = store->GetFeatures(clip_id);
  ASSERT_TRUE(features.ok()) << features.status();
  EXPECT_EQ(*features, clip.features);  // bit-exact
  auto raw = store->GetRawAmc(clip_id);
  ASSERT_TRUE(raw.ok()) << raw.status();
  EXPECT_EQ(*raw, clip.amc);
  auto reader = store->OpenRawAmc(clip_id);
  ASSERT_TRUE(reader.ok()) << reader.status();
  EXPECT_EQ(reader->size(), static_cast<std::int64_t>(clip.amc.size()));
  EXPECT_EQ(reader->content_hash(), record->content_hash);
  std::string pieces;
  char piece[1000];
  while (true) {
    auto n = reader->Read(piece, sizeof(piece));
    ASSERT_TRUE(n.ok()) << n.status();
    if (*n == 0) break;
    pieces.append(piece, *n);
  }
  EXPECT_EQ(pieces, clip.amc);
  auto quantization = store->GetQuantization(clip_id, version);
  ASSERT_TRUE(quantization.ok()) << quantization.status();
  EXPECT_EQ(quantization->runs, clip.quantization->runs);
  EXPECT_EQ(quantization->histogram, clip.quantization->histogram);
  auto codebook = store->GetActiveCodebook();
  ASSERT_TRUE(codebook.ok()) << codebook.status();
  EXPECT_EQ(codebook->version, version);
  EXPECT_EQ(codebook->serialized, "codebook-bytes-v1");
  EXPECT_TRUE(codebook->active);

  auto stats = store->GetStats();
  ASSERT_TRUE(stats.ok()) << stats.status();
  EXPECT_EQ(stats->skeleton_count, 1);
  EXPECT_EQ(stats->clip_count, 1);
  EXPECT_EQ(stats->frame_count, clip.metadata.frame_count);
  EXPECT_EQ(stats->window_count, 125);
  EXPECT_EQ(stats->codebook_count, 1);
  EXPECT_EQ(stats->active_codebook_version, version);
  EXPECT_EQ(stats->schema_version, MotionStore::LatestSchemaVersion());
  EXPECT_GT(stats->file_size_bytes, 0);
  EXPECT_TRUE(store->CheckIntegrity().ok());
}

TEST(MotionStoreTest, RawAmcIsCompressed) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("motion.db"));
  ASSERT_NE(store, nullptr);
  TestClip clip = MakeTestClip("big", AddSkeleton(*store, "s"), 1, 20, /*amc_kib=*/2048);
  AddClip(*store, clip);
  auto stats = store->GetStats();
  ASSERT_TRUE(stats.ok());
  EXPECT_LT(stats->file_size_bytes, static_cast<std::int64_t>(clip.amc.size()) * 3 / 4);
}

TEST(MotionStoreTest, StoresEncodersOutputAndRefusesAHashOnlyEncodingWhenRetaining) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("motion.db"));
  ASSERT_NE(store, nullptr);
  TestClip clip = MakeTestClip("chunked", AddSkeleton(*store, "s"), 1);
  auto encoder = store->NewAmcEncoder();
  ASSERT_TRUE(encoder.ok());
  for (std::size_t at = 0; at < clip.amc.size(); at += 1000) {
    ASSERT_TRUE(encoder->Append(std::string_view(clip.amc).substr(at, 1000)).ok());
  }
  NewClip chunked = clip.ToNewClip();
  auto encoded = encoder->Finish();
  ASSERT_TRUE(encoded.ok());
  chunked.amc = *std::move(encoded);
  auto put = store->PutClip(chunked);
  ASSERT_TRUE(put.ok()) << put.status();
  auto raw = store->GetRawAmc(put->id);
  ASSERT_TRUE(raw.ok()) << raw.status();
  EXPECT_EQ(*raw, clip.amc);

  NewClip hash_only = MakeTestClip("hash only", chunked.metadata.skeleton_id, 2).ToNewClip();
  auto hashed = EncodeAmc("some AMC", /*compress=*/false);
  ASSERT_TRUE(hashed.ok());
  hash_only.amc = *std::move(hashed);
  EXPECT_EQ(store->PutClip(hash_only).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(testing::CountRows(dir.File("motion.db"), "clips"), 1);
}

TEST(MotionStoreTest, RetentionOffKeepsHashButNotBytes) {
  TempDir dir;
  StoreOptions options;
  options.retain_raw_amc = false;
  auto store = OpenOrDie(dir.File("motion.db"), options);
  ASSERT_NE(store, nullptr);
  TestClip clip = MakeTestClip("c", AddSkeleton(*store, "s"), 1);
  std::int64_t id = AddClip(*store, clip);
  auto raw = store->GetRawAmc(id);
  EXPECT_EQ(raw.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(raw.status().message(), HasSubstr("retention"));
  EXPECT_THAT(store->OpenRawAmc(id).status().message(), HasSubstr("retention"));
  EXPECT_EQ(store->OpenRawAmc(id + 1).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(testing::CountRows(dir.File("motion.db"), "clip_raw_amc"), 0);
  auto record = store->GetClip(id);
  ASSERT_TRUE(record.ok());
  EXPECT_FALSE(record->has_raw_amc);
  EXPECT_EQ(record->content_hash.size(), 64u);
  // Identity still works without the bytes.
  auto again = store->PutClip(clip.ToNewClip());
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->already_existed);
  EXPECT_EQ(again->id, id);
}

TEST(MotionStoreTest, UploadsAreIdempotentByContentSkeletonAndName) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("motion.db"));
  ASSERT_NE(store, nullptr);
  auto first = store->PutSkeleton(MakeSkeleton("07"));
  auto second = store->PutSkeleton(MakeSkeleton("07"));
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_FALSE(first->already_existed);
  EXPECT_TRUE(second->already_existed);
  EXPECT_EQ(first->id, second->id);
  std::int64_t other_skeleton = AddSkeleton(*store, "08");
  EXPECT_NE(other_skeleton, first->id);

  TestClip clip = MakeTestClip("07_01", first->id, 1);
  std::int64_t id = AddClip(*store, clip);
  auto repeat = store->PutClip(clip.ToNewClip());
  ASSERT_TRUE(repeat.ok());
  EXPECT_TRUE(repeat->already_existed);
  EXPECT_EQ(repeat->id, id);

  TestClip renamed = clip;
  renamed.metadata.name = "07_01_copy";
  EXPECT_NE(AddClip(*store, renamed), id);
  TestClip other_bytes = clip;
  other_bytes.amc += "\n";
  EXPECT_NE(AddClip(*store, other_bytes), id);
  TestClip other_skeleton_clip = clip;
  other_skeleton_clip.metadata.skeleton_id = other_skeleton;
  EXPECT_NE(AddClip(*store, other_skeleton_clip), id);
  EXPECT_EQ(testing::CountRows(dir.File("motion.db"), "clips"), 4);
}

TEST(MotionStoreTest, ListsWithPagingAndFilters) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("motion.db"));
  ASSERT_NE(store, nullptr);
  std::int64_t skeleton = AddSkeleton(*store, "s");
  std::vector<std::int64_t> ids;
  for (std::uint32_t seed = 0; seed < 25; ++seed) {
    ids.push_back(AddClip(*store, MakeTestClip("clip" + std::to_string(seed), skeleton, seed)));
  }
  // Paging over everything visits each clip once, in id order.
  std::vector<std::int64_t> seen;
  std::int64_t cursor = 0;
  int pages = 0;
  do {
    auto page = store->ListClips({}, cursor, 10);
    ASSERT_TRUE(page.ok()) << page.status();
    for (const ClipRecord& clip : page->clips) seen.push_back(clip.id);
    cursor = page->next_cursor;
    ++pages;
  } while (cursor != 0);
  EXPECT_EQ(seen, ids);
  EXPECT_EQ(pages, 3);

  ClipFilter walk;
  walk.label = "walk";  // even seeds
  auto walks = store->ListClips(walk, 0, 100);
  ASSERT_TRUE(walks.ok());
  EXPECT_EQ(walks->clips.size(), 13u);
  EXPECT_EQ(walks->next_cursor, 0);
  for (const ClipRecord& clip : walks->clips) EXPECT_EQ(clip.metadata.label, "walk");

  ClipFilter combined;
  combined.label = "walk";
  combined.subject = "subject-0";                               // seed % 3 == 0
  combined.tags = {{"session", "0"}, {"source", "synthetic"}};  // seed % 4 == 0
  auto matches = store->ListClips(combined, 0, 100);
  ASSERT_TRUE(matches.ok());
  std::vector<std::string> names;
  for (const ClipRecord& clip : matches->clips) names.push_back(clip.metadata.name);
  EXPECT_THAT(names, ElementsAre("clip0", "clip12", "clip24"));
  EXPECT_THAT(matches->clips[0].metadata.tags,
              ElementsAre(Pair("session", "0"), Pair("source", "synthetic")));

  ClipFilter none;
  none.tags = {{"source", "clinic"}};
  auto empty = store->ListClips(none, 0, 100);
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->clips.empty());

  EXPECT_EQ(store->ListClips({}, 0, 0).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(store->ListClips({}, 0, 1001).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(store->ListClips({}, -1, 10).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(MotionStoreTest, DeleteRemovesEverythingHangingOffTheClip) {
  TempDir dir;
  const std::string path = dir.File("motion.db");
  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);
  std::int64_t skeleton = AddSkeleton(*store, "s");
  auto version = store->AddCodebook("cb");
  ASSERT_TRUE(version.ok());
  ASSERT_TRUE(store->ActivateCodebook(*version, {}).ok());
  TestClip keep = MakeTestClip("keep", skeleton, 1);
  TestClip drop = MakeTestClip("drop", skeleton, 2);
  keep.QuantizeUnder(*version, 1);
  drop.QuantizeUnder(*version, 2);
  std::int64_t keep_id = AddClip(*store, keep);
  std::int64_t drop_id = AddClip(*store, drop);

  ASSERT_TRUE(store->DeleteClip(drop_id).ok());
  EXPECT_EQ(store->DeleteClip(drop_id).code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store->GetClip(drop_id).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store->GetFeatures(drop_id).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store->GetRawAmc(drop_id).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store->GetQuantization(drop_id, *version).status().code(), absl::StatusCode::kNotFound);
  for (const char* table : {"clips", "clip_raw_amc", "clip_features", "quantizations"}) {
    EXPECT_EQ(testing::CountRows(path, table), 1) << table;
  }
  EXPECT_EQ(testing::CountRows(path, "clip_tags"), 2);
  EXPECT_TRUE(store->GetClip(keep_id).ok());
  // The same upload can come back after a delete.
  EXPECT_NE(AddClip(*store, drop), drop_id);
}

TEST(MotionStoreTest, ActivationSwitchesVersionsAtomically) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("motion.db"));
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->GetActiveCodebook().status().code(), absl::StatusCode::kNotFound);
  std::int64_t skeleton = AddSkeleton(*store, "s");
  // Clips uploaded before any codebook carry no quantization.
  std::vector<TestClip> clips;
  std::vector<std::int64_t> ids;
  for (std::uint32_t seed = 0; seed < 5; ++seed) {
    clips.push_back(MakeTestClip("c" + std::to_string(seed), skeleton, seed));
    ids.push_back(AddClip(*store, clips.back()));
  }
  auto index = store->LoadActiveIndex();
  ASSERT_TRUE(index.ok());
  EXPECT_EQ(index->codebook_version, 0);
  EXPECT_TRUE(index->clips.empty());

  auto v1 = store->AddCodebook("cb1");
  auto v2 = store->AddCodebook("cb2");
  ASSERT_TRUE(v1.ok() && v2.ok());
  EXPECT_EQ(*v1, 1);
  EXPECT_EQ(*v2, 2);
  auto quantize_all = [&](std::int64_t version, std::size_t count) {
    std::map<std::int64_t, Quantization> out;
    for (std::size_t i = 0; i < count; ++i) {
      out[ids[i]] = MakeQuantization(clips[i].features, version * 10 + i);
    }
    return out;
  };
  // Missing one clip: refused, nothing written, nothing activated.
  absl::Status partial = store->ActivateCodebook(*v1, quantize_all(*v1, 4));
  EXPECT_EQ(partial.code(), absl::StatusCode::kAborted) << partial;
  EXPECT_EQ(store->GetQuantization(ids[0], *v1).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store->GetActiveCodebook().status().code(), absl::StatusCode::kNotFound);

  ASSERT_TRUE(store->ActivateCodebook(*v1, quantize_all(*v1, 5)).ok());
  index = store->LoadActiveIndex();
  ASSERT_TRUE(index.ok());
  EXPECT_EQ(index->codebook_version, *v1);
  ASSERT_EQ(index->clips.size(), 5u);
  EXPECT_EQ(index->clips[2].quantization.histogram,
            MakeQuantization(clips[2].features, *v1 * 10 + 2).histogram);
  EXPECT_THAT(index->clips[2].clip.metadata.tags, ::testing::SizeIs(2));

  // A clip quantized under a stale or unknown version is refused while v1 is active.
  TestClip late = MakeTestClip("late", skeleton, 9);
  EXPECT_EQ(store->PutClip(late.ToNewClip()).status().code(), absl::StatusCode::kAborted);
  late.QuantizeUnder(*v2, 1);
  EXPECT_EQ(store->PutClip(late.ToNewClip()).status().code(), absl::StatusCode::kAborted);
  late.QuantizeUnder(*v1, 1);
  ids.push_back(AddClip(*store, late));
  clips.push_back(late);

  ASSERT_TRUE(store->ActivateCodebook(*v2, quantize_all(*v2, 6)).ok());
  auto active = store->GetActiveCodebook();
  ASSERT_TRUE(active.ok());
  EXPECT_EQ(active->serialized, "cb2");
  auto old = store->GetCodebook(*v1);
  ASSERT_TRUE(old.ok());
  EXPECT_FALSE(old->active);
  index = store->LoadActiveIndex();
  ASSERT_TRUE(index.ok());
  EXPECT_EQ(index->codebook_version, *v2);
  ASSERT_EQ(index->clips.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(index->clips[i].clip.id, ids[i]);
    EXPECT_EQ(index->clips[i].quantization.histogram,
              MakeQuantization(clips[i].features, *v2 * 10 + i).histogram);
  }
  // Older versions stay readable.
  EXPECT_TRUE(store->GetQuantization(ids[0], *v1).ok());
  EXPECT_EQ(store->ActivateCodebook(99, {}).code(), absl::StatusCode::kNotFound);
}

TEST(MotionStoreTest, ForEachFeaturesVisitsEveryClipInOrder) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("motion.db"));
  ASSERT_NE(store, nullptr);
  std::int64_t skeleton = AddSkeleton(*store, "s");
  std::vector<TestClip> clips;
  std::vector<std::int64_t> ids;
  for (std::uint32_t seed = 0; seed < 4; ++seed) {
    clips.push_back(MakeTestClip("c" + std::to_string(seed), skeleton, seed, 10 + seed));
    ids.push_back(AddClip(*store, clips.back()));
  }
  std::size_t visited = 0;
  ASSERT_TRUE(store
                  ->ForEachFeatures([&](std::int64_t id, const FeatureMatrix& features) {
                    EXPECT_EQ(id, ids[visited]);
                    EXPECT_EQ(features, clips[visited].features);
                    ++visited;
                    return absl::OkStatus();
                  })
                  .ok());
  EXPECT_EQ(visited, 4u);
  absl::Status stopped = store->ForEachFeatures(
      [](std::int64_t, const FeatureMatrix&) { return absl::CancelledError("enough"); });
  EXPECT_EQ(stopped.code(), absl::StatusCode::kCancelled);
}

TEST(MotionStoreTest, RejectsMalformedInputAndStoresNothing) {
  TempDir dir;
  const std::string path = dir.File("motion.db");
  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);
  std::int64_t skeleton = AddSkeleton(*store, "s");
  TestClip good = MakeTestClip("good", skeleton, 1);

  auto expect_invalid = [&](TestClip clip, const std::string& message) {
    auto put = store->PutClip(clip.ToNewClip());
    EXPECT_EQ(put.status().code(), absl::StatusCode::kInvalidArgument) << message;
    EXPECT_THAT(put.status().message(), HasSubstr(message));
  };
  TestClip bad = good;
  bad.metadata.name = "";
  expect_invalid(bad, "empty name");
  bad = good;
  bad.metadata.fps = 0;
  expect_invalid(bad, "fps");
  bad = good;
  bad.features(3, 1) = std::nan("");
  expect_invalid(bad, "non-finite");
  bad = good;
  bad.features.resize(0, 3);
  expect_invalid(bad, "no feature windows");
  bad = good;
  bad.metadata.tags = {{"k", "1"}, {"k", "2"}};
  expect_invalid(bad, "repeated");
  bad = good;
  bad.stride_seconds = -1;
  expect_invalid(bad, "stride");
  bad = good;
  bad.QuantizeUnder(1, 0);
  bad.quantization->runs.back().length += 1;
  expect_invalid(bad, "runs cover");
  bad = good;
  bad.QuantizeUnder(1, 0);
  bad.quantization->histogram[0] += 0.5;
  expect_invalid(bad, "sums to");

  TestClip orphan = good;
  orphan.metadata.skeleton_id = 12345;
  EXPECT_EQ(store->PutClip(orphan.ToNewClip()).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(store->PutSkeleton({"", "x", "y"}).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(store->AddCodebook("").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(testing::CountRows(path, "clips"), 0);
  EXPECT_EQ(testing::CountRows(path, "clip_features"), 0);
  EXPECT_EQ(testing::CountRows(path, "codebooks"), 0);

  StoreOptions bad_level;
  bad_level.zstd_level = 0;
  EXPECT_EQ(MotionStore::Open(path, bad_level).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace motionq::storage
