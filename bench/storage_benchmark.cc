// MotionStore throughput on a real file in the system temp folder:
//   BM_IngestClip       PutClip of synthetic 2,000-frame clips (130 windows of features, a
//                       quantization, two tags, ~1.5 MB of AMC text), one transaction and
//                       fsync (synchronous=FULL) each; args: retain raw AMC, zstd level.
//   BM_LoadActiveIndex  MotionStore::Open + LoadActiveIndex over 100,000 clips. The file is
//                       populated once with plain SQL in one transaction (setup, untimed).
//
//   build-*/bin/storage_benchmark [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "storage/internal/codec.h"
#include "storage/internal/sqlite.h"
#include "storage/motion_store.h"

namespace motionq::storage {
namespace {

constexpr int kFrames = 2000;
constexpr int kWindowFrames = 60;  // 0.5 s at 120 fps
constexpr int kStrideFrames = 15;  // 0.125 s at 120 fps
constexpr int kWindows = (kFrames - kWindowFrames) / kStrideFrames + 1;

// CMU's 29 segments and their AMC value counts (62 channels).
constexpr std::pair<const char*, int> kSegments[] = {
    {"root", 6},      {"lowerback", 3}, {"upperback", 3}, {"thorax", 3},   {"lowerneck", 3},
    {"upperneck", 3}, {"head", 3},      {"rclavicle", 2}, {"rhumerus", 3}, {"rradius", 1},
    {"rwrist", 1},    {"rhand", 2},     {"rfingers", 1},  {"rthumb", 2},   {"lclavicle", 2},
    {"lhumerus", 3},  {"lradius", 1},   {"lwrist", 1},    {"lhand", 2},    {"lfingers", 1},
    {"lthumb", 2},    {"rfemur", 3},    {"rtibia", 1},    {"rfoot", 2},    {"rtoes", 1},
    {"lfemur", 3},    {"ltibia", 1},    {"lfoot", 2},     {"ltoes", 1}};

std::string SyntheticAmc(std::mt19937& rng) {
  std::normal_distribution<double> step(0.0, 0.8);
  std::vector<double> angles(62, 0.0);
  std::string amc = ":FULLY-SPECIFIED\n:DEGREES\n";
  char number[32];
  for (int frame = 1; frame <= kFrames; ++frame) {
    amc += std::to_string(frame) + "\n";
    int channel = 0;
    for (const auto& [name, count] : kSegments) {
      amc += name;
      for (int i = 0; i < count; ++i, ++channel) {
        angles[channel] += step(rng);
        std::snprintf(number, sizeof(number), " %g", angles[channel]);
        amc += number;
      }
      amc += "\n";
    }
  }
  return amc;
}

Quantization SyntheticQuantization(std::mt19937& rng) {
  Quantization q;
  q.histogram.fill(0);
  std::uniform_int_distribution<int> symbol(0, kSymbolCount - 1), length(1, 12);
  std::uint32_t covered = 0;
  while (covered < kWindows) {
    auto run = std::min<std::uint32_t>(length(rng), kWindows - covered);
    q.runs.push_back({static_cast<Symbol>(symbol(rng)), run});
    q.histogram[static_cast<int>(q.runs.back().symbol)] += static_cast<double>(run) / kWindows;
    covered += run;
  }
  return q;
}

FeatureMatrix SyntheticFeatures(std::mt19937& rng) {
  std::uniform_real_distribution<double> singular(0.0, 400.0);
  FeatureMatrix features(kWindows, 3);
  for (Eigen::Index i = 0; i < features.size(); ++i) features.data()[i] = singular(rng);
  return features;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

void RemoveDatabase(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
}

void BM_IngestClip(benchmark::State& state) {
  StoreOptions options;
  options.retain_raw_amc = state.range(0) != 0;
  options.zstd_level = static_cast<int>(state.range(1));
  const std::string path = TempPath("motionq-bench-ingest.db");
  RemoveDatabase(path);
  auto store = MotionStore::Open(path, options);
  if (!store.ok()) {
    state.SkipWithError(std::string(store.status().message()).c_str());
    return;
  }
  auto skeleton = (*store)->PutSkeleton({"bench", ":name bench", "root:tx,ty,tz,rx,ry,rz"});
  auto version = (*store)->AddCodebook("codebook");
  if (!skeleton.ok() || !version.ok() || !(*store)->ActivateCodebook(*version, {}).ok()) {
    state.SkipWithError("setup failed");
    return;
  }
  std::mt19937 rng(42);
  const std::string amc = SyntheticAmc(rng);
  NewClip clip;
  clip.metadata.label = "walk";
  clip.metadata.subject = "86";
  clip.metadata.tags = {{"session", "1"}, {"site", "bench"}};
  clip.metadata.fps = 120.0;
  clip.metadata.frame_count = kFrames;
  clip.metadata.skeleton_id = skeleton->id;
  clip.features = SyntheticFeatures(rng);
  clip.window_seconds = 0.5;
  clip.stride_seconds = 0.125;
  clip.codebook_version = *version;
  clip.quantization = SyntheticQuantization(rng);
  std::int64_t n = 0;
  for (auto _ : state) {
    clip.metadata.name = "clip-" + std::to_string(n++);  // a new identity each time
    auto encoded = (*store)->EncodeAmc(amc);  // hashing and compression are part of ingest
    if (!encoded.ok()) {
      state.SkipWithError("EncodeAmc failed");
      break;
    }
    clip.amc = *std::move(encoded);
    auto put = (*store)->PutClip(clip);
    if (!put.ok() || put->already_existed) {
      state.SkipWithError("PutClip failed");
      break;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(amc.size()));
  state.counters["amc_MiB"] = static_cast<double>(amc.size()) / (1 << 20);
  auto stats = (*store)->GetStats();
  if (stats.ok() && stats->clip_count > 0) {
    state.counters["db_KiB_per_clip"] =
        static_cast<double>(stats->file_size_bytes) / 1024 / stats->clip_count;
  }
  store->reset();
  RemoveDatabase(path);
}
BENCHMARK(BM_IngestClip)
    ->ArgNames({"retain", "zstd"})
    ->Args({0, 1})  // the level is unused without retention
    ->Args({1, 1})
    ->Args({1, 6})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()  // fsync waits are the point: count wall-clock time, not CPU
    ->MinTime(2.0);

// Writes `clips` clips with features, tags and an active quantization straight into a fresh
// store file, bypassing PutClip's per-clip fsync so setup takes seconds rather than minutes.
absl::Status PopulateIndexedStore(const std::string& path, int clips) {
  {
    auto store = MotionStore::Open(path);
    if (!store.ok()) return store.status();
  }
  using internal::Connection;
  auto db = Connection::Open(path, Connection::Mode::kReadWriteCreate, 5000);
  if (!db.ok()) return db.status();
  Connection& c = **db;
  if (absl::Status s =
          c.Execute("PRAGMA synchronous = OFF; BEGIN;"
                    "INSERT INTO skeletons VALUES (1, 'bench', ':name bench', 'h', 'root:tx', 0);"
                    "INSERT INTO codebooks VALUES (1, 0, x'00');"
                    "INSERT INTO active_codebook VALUES (1, 1);");
      !s.ok()) {
    return s;
  }
  std::mt19937 rng(7);
  const char* labels[] = {"walk", "run", "jump", "kick", "dance", "sit", "climb", "box"};
  for (int id = 1; id <= clips; ++id) {
    auto clip =
        c.Prepare("INSERT INTO clips VALUES (?, 1, ?, ?, ?, 120.0, 2000, ?, 0, ?, 0.5, 0.125, 0)");
    if (!clip.ok()) return clip.status();
    char hash[65];
    std::snprintf(hash, sizeof(hash), "%064x", id);
    if (absl::Status s = (*clip)
                             ->BindInt64(1, id)
                             .BindText(2, "clip_" + std::to_string(id))
                             .BindText(3, std::to_string(id % 144))
                             .BindText(4, labels[id % 8])
                             .BindText(5, hash)
                             .BindInt64(6, kWindows)
                             .Run();
        !s.ok()) {
      return s;
    }
    auto tag = c.Prepare("INSERT INTO clip_tags VALUES (?, ?, ?)");
    if (!tag.ok()) return tag.status();
    for (const char* key : {"session", "site"}) {
      (*tag)->Reset();
      if (absl::Status s = (*tag)->BindInt64(1, id).BindText(2, key).BindText(3, "x").Run();
          !s.ok()) {
        return s;
      }
    }
    auto features = c.Prepare("INSERT INTO clip_features VALUES (?, ?)");
    if (!features.ok()) return features.status();
    if (absl::Status s = (*features)
                             ->BindInt64(1, id)
                             .BindBlob(2, internal::EncodeFeatures(SyntheticFeatures(rng)))
                             .Run();
        !s.ok()) {
      return s;
    }
    Quantization q = SyntheticQuantization(rng);
    auto quantization = c.Prepare("INSERT INTO quantizations VALUES (?, 1, ?, ?)");
    if (!quantization.ok()) return quantization.status();
    if (absl::Status s = (*quantization)
                             ->BindInt64(1, id)
                             .BindBlob(2, internal::EncodeRuns(q.runs))
                             .BindBlob(3, internal::EncodeHistogram(q.histogram))
                             .Run();
        !s.ok()) {
      return s;
    }
  }
  return c.Execute("COMMIT; PRAGMA wal_checkpoint(TRUNCATE);");
}

void BM_LoadActiveIndex(benchmark::State& state) {
  const int clips = static_cast<int>(state.range(0));
  const std::string path = TempPath("motionq-bench-index.db");
  RemoveDatabase(path);
  const auto setup_start = std::chrono::steady_clock::now();
  if (absl::Status s = PopulateIndexedStore(path, clips); !s.ok()) {
    state.SkipWithError(std::string(s.message()).c_str());
    return;
  }
  const std::chrono::duration<double> setup = std::chrono::steady_clock::now() - setup_start;
  for (auto _ : state) {
    auto store = MotionStore::Open(path);
    if (!store.ok()) {
      state.SkipWithError("open failed");
      break;
    }
    auto index = (*store)->LoadActiveIndex();
    if (!index.ok() || static_cast<int>(index->clips.size()) != clips) {
      state.SkipWithError("LoadActiveIndex failed or returned the wrong count");
      break;
    }
    benchmark::DoNotOptimize(index->clips.data());
  }
  state.SetItemsProcessed(state.iterations() * clips);
  state.counters["setup_s"] = setup.count();
  state.counters["db_MiB"] = static_cast<double>(std::filesystem::file_size(path)) / (1 << 20);
  RemoveDatabase(path);
}
BENCHMARK(BM_LoadActiveIndex)
    ->Arg(100'000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace
}  // namespace motionq::storage

BENCHMARK_MAIN();
