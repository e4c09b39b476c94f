// Speed of the quantization pipeline: window features plus quantization of parsed clips
// (frames/s), histogram k-NN over 100,000 clips, and DTW re-ranking.
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "core/codebook_file.h"
#include "core/dtw.h"
#include "core/feature_layout.h"
#include "core/knn.h"
#include "core/quantization.h"
#include "core/window_features.h"

namespace motionq {
namespace {

const Codebook& DefaultCodebook() {
  static const Codebook* codebook =
      new Codebook(*ReadCodebookFile(MOTIONQ_SOURCE_DIR "/data/default_codebook.pb"));
  return *codebook;
}

const Skeleton& CmuSkeleton() {
  static const Skeleton* skeleton = new Skeleton(*ReadAsfFile(MOTIONQ_TEST_DATA_DIR "/131.asf"));
  return *skeleton;
}

// A real clip (131_07: 120 fps) repeated to `repeats` times its length, as a long upload.
Motion LongClip(int repeats) {
  const Motion clip = *ReadAmcFile(MOTIONQ_TEST_DATA_DIR "/131_07.amc", CmuSkeleton());
  Motion motion = clip;
  for (int r = 1; r < repeats; ++r) {
    motion.values.insert(motion.values.end(), clip.values.begin(), clip.values.end());
  }
  return motion;
}

void BM_FeaturesAndQuantize(benchmark::State& state) {
  const Motion motion = LongClip(static_cast<int>(state.range(0)));
  const BodyPartChannels parts = *ResolveBodyParts(CmuSkeleton(), CmuBodyPartMap());
  const Codebook& codebook = DefaultCodebook();
  for (auto _ : state) {
    absl::StatusOr<FeatureMatrix> features = ExtractFeatures(motion, parts, codebook.features());
    QuantizedClip clip = QuantizeFeatures(codebook, *features);
    benchmark::DoNotOptimize(clip.histogram);
  }
  state.SetItemsProcessed(state.iterations() * motion.frame_count());
  state.counters["frames"] = motion.frame_count();
}
BENCHMARK(BM_FeaturesAndQuantize)->Arg(1)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_FeaturesOnly(benchmark::State& state) {
  const Motion motion = LongClip(20);
  const BodyPartChannels parts = *ResolveBodyParts(CmuSkeleton(), CmuBodyPartMap());
  FeatureConfig config;
  config.variant = static_cast<FeatureVariant>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(ExtractFeatures(motion, parts, config));
  state.SetItemsProcessed(state.iterations() * motion.frame_count());
  state.SetLabel(std::string(FeatureVariantName(config.variant)));
}
BENCHMARK(BM_FeaturesOnly)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

// Feature version 2 (joint rotations from the rig) against version 1 on the same clip, default
// variant: the rotation vectors cost trigonometry per joint and frame that channel values do not.
void BM_FeaturesByVersion(benchmark::State& state) {
  const Motion motion = LongClip(20);
  const FeatureLayout layout = *FeatureLayoutOf(CmuSkeleton());
  FeatureConfig config;
  config.version = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(ExtractFeatures(motion, layout, config));
  state.SetItemsProcessed(state.iterations() * motion.frame_count());
  state.SetLabel(config.version == kChannelValueFeatures ? "channel values" : "joint rotations");
}
BENCHMARK(BM_FeaturesByVersion)
    ->Arg(kChannelValueFeatures)
    ->Arg(kJointRotationFeatures)
    ->Unit(benchmark::kMicrosecond);

// Histograms of short clips: counts of 10..40 windows over a skewed symbol distribution, so
// that many clips share a histogram and the k-th distance is tied by thousands of others.
Histogram CoarseHistogram(std::mt19937_64& rng) {
  std::discrete_distribution<int> symbol({32, 16, 12, 8, 6, 4, 2, 1});
  const int windows = std::uniform_int_distribution<int>(10, 40)(rng);
  Histogram h{};
  for (int w = 0; w < windows; ++w) h[symbol(rng)] += 1.0 / windows;
  return h;
}

Histogram FineHistogram(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0, 1);
  Histogram h;
  double total = 0;
  for (double& bin : h) total += bin = unit(rng);
  for (double& bin : h) bin /= total;
  return h;
}

// Arguments: clips, metric, coarse (0: uniform random bins, 1: CoarseHistogram), scan kernel.
// Queries are stored histograms, as SearchById's are.
void BM_HistogramKnn(benchmark::State& state) {
  const auto kernel = static_cast<InstructionSet>(state.range(3));
  if (!IsSupported(kernel)) {
    state.SkipWithError("scan kernel not supported by this CPU");
    return;
  }
  std::mt19937_64 rng(1);
  const auto histogram = state.range(2) ? CoarseHistogram : FineHistogram;
  HistogramIndex index(kernel);
  std::vector<Histogram> stored;
  for (int i = 0; i < state.range(0); ++i) {
    stored.push_back(histogram(rng));
    (void)index.Add(i, stored.back());
  }
  const HistogramMetric metric = static_cast<HistogramMetric>(state.range(1));
  std::size_t query = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(index.Search(stored[query], 10, metric));
    query = (query + 7919) % stored.size();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetLabel(std::string(HistogramMetricName(metric)) + (state.range(2) ? " coarse " : " ") +
                 std::string(InstructionSetName(kernel)));
}
// Every metric on the kernel this CPU runs fastest; chi-square (the default) on every kernel.
void KnnArguments(benchmark::internal::Benchmark* benchmark) {
  const auto fastest = static_cast<std::int64_t>(FastestInstructionSet());
  for (int metric = 0; metric < 4; ++metric) benchmark->Args({100000, metric, 0, fastest});
  benchmark->Args({100000, 0, 1, fastest});
  for (InstructionSet kernel :
       {InstructionSet::kAvx512, InstructionSet::kAvx2, InstructionSet::kBaseline}) {
    if (!IsSupported(kernel)) continue;
    for (int coarse = 0; coarse < 2; ++coarse) {
      if (kernel == FastestInstructionSet() && coarse == 0) continue;  // listed above
      benchmark->Args({100000, 2, coarse, static_cast<std::int64_t>(kernel)});
    }
  }
}
BENCHMARK(BM_HistogramKnn)->Apply(KnnArguments)->Unit(benchmark::kMicrosecond);

void BM_DtwFeatures(benchmark::State& state) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> normal(0, 1);
  FeatureMatrix a(state.range(0), 3), b(state.range(0) * 5 / 4, 3);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(rng);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = normal(rng);
  const DtwOptions options{.band_fraction = 0.2};
  for (auto _ : state) benchmark::DoNotOptimize(DtwDistance(a, b, options));
}
BENCHMARK(BM_DtwFeatures)->Arg(100)->Arg(400)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace motionq

BENCHMARK_MAIN();
