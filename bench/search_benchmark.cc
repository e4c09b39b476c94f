// search_benchmark: exact and approximate DTW search over a realistic in-process index, against
// brute force in the same run.
//
// The database is made by tools/motion_corpus.h from real clips (default: the CMU clips beside
// the checkout), quantized by the shipped default codebook, so lengths, features and histograms
// follow real data. Queries alternate between stored clips (searched by id, themselves
// excluded) and altered copies of stored clips (time warp and noise, as new uploads).
//
//   exact        ClipIndex::Search, DTW over features, k 10: p50 / p99 latency, and the share
//                of clips each stage of the cascade drops
//   brute force  DtwDistance over every clip, on the first --brute-force-queries queries, with
//                a check that the exact search returned the same ids and distances
//   approximate  --candidates C: p50 and recall@1 / recall@10 against the exact results
//   histogram    histogram-only search p50
//   distractors  20 real clips stored once among altered copies of the other clips; a 60 fps
//                re-recording of each (0.5 degree noise) must find its original first
//   memory       VmRSS after the index is built
//
//   search_benchmark [--clips 10000,100000] [--queries 200] [--threads 1] ... (--help)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "bench/measurements.h"
#include "core/asf_reader.h"
#include "core/codebook_file.h"
#include "core/quantization.h"
#include "core/window_features.h"
#include "search/clip_index.h"
#include "tools/clip_list.h"
#include "tools/clip_set.h"
#include "tools/distractor_check.h"
#include "tools/motion_corpus.h"
#include "util/command_line.h"

namespace motionq {
namespace {

using bench::Percentile;
using bench::ProcStatusKb;
using bench::ThreadCpuMilliseconds;

using Clock = std::chrono::steady_clock;

struct Flags {
  std::vector<int> clips = {10000, 100000};
  int queries = 200;
  int brute_force_queries = 10;
  int k = 10;
  double band = search::kDefaultBand;
  int threads = 1;
  std::vector<int> candidates = {16, 64, 256};
  std::vector<int> distractor_sizes = {1000, 10000, 100000};
  std::string cmu_dir = std::string(MOTIONQ_SHARED_DATA_DIR) + "/cmu";
  // For clips whose subject has no ASF (CMU skeletons share one topology and dof layout).
  std::string fallback_skeleton = "07.asf";
  std::string codebook = std::string(MOTIONQ_SOURCE_DIR) + "/data/default_codebook.pb";
  std::uint64_t seed = 1;
};

double Milliseconds(Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

search::IndexedClipInfo Indexed(std::int64_t id, std::string name, const FeatureMatrix& raw,
                                const Codebook& codebook) {
  search::IndexedClipInfo clip = search::IndexUnderCodebook(codebook, raw);
  clip.clip_id = id;
  clip.name = std::move(name);
  return clip;
}

struct Query {
  search::IndexedClipInfo clip;  // clip_id 0 for an altered copy
  std::optional<std::int64_t> exclude;
};

void PrintLengths(const char* what, std::vector<double> lengths) {
  const double mean = std::accumulate(lengths.begin(), lengths.end(), 0.0) / lengths.size();
  std::printf("%-28s windows: median %.0f, mean %.0f, p90 %.0f, max %.0f\n", what,
              Percentile(lengths, 0.5), mean, Percentile(lengths, 0.9), Percentile(lengths, 1.0));
}

void RunSize(int size, const Flags& flags, const std::vector<FeatureMatrix>& sources,
             const Codebook& codebook) {
  std::printf("\n== %d clips ==\n", size);
  const long rss_before = ProcStatusKb("VmRSS:");
  tools::MotionCorpus corpus(sources, flags.seed);
  std::vector<search::IndexedClipInfo> clips;
  std::vector<FeatureMatrix> raw;  // for altered copies
  std::vector<double> lengths;
  clips.reserve(size);
  const auto built = Clock::now();
  for (int i = 0; i < size; ++i) {
    tools::CorpusClip made = corpus.Next();
    lengths.push_back(static_cast<double>(made.features.rows()));
    if (i < flags.queries) raw.push_back(made.features);
    clips.push_back(Indexed(i + 1, made.name, made.features, codebook));
  }
  PrintLengths("database clips", lengths);
  search::ClipIndex index;
  index.Reset(1, std::move(clips));
  std::printf("index built in %.1f s; VmRSS %+.0f MB (%.0f MB in all)\n",
              Milliseconds(Clock::now() - built) / 1000,
              (ProcStatusKb("VmRSS:") - rss_before) / 1024.0, ProcStatusKb("VmRSS:") / 1024.0);

  std::mt19937_64 random(flags.seed + 7);
  std::vector<Query> queries;
  for (int q = 0; q < flags.queries; ++q) {
    const std::int64_t id = std::uniform_int_distribution<std::int64_t>(1, size)(random);
    if (q % 2 == 0) {
      queries.push_back({*index.Find(id), id});
    } else {
      const FeatureMatrix& stored = raw[q % raw.size()];
      queries.push_back({Indexed(0, "altered", corpus.Alter(stored), codebook), std::nullopt});
    }
  }

  search::SearchOptions exact;
  exact.k = flags.k;
  exact.band_fraction = flags.band;
  exact.threads = flags.threads;
  std::vector<std::vector<search::SearchHit>> exact_hits;
  std::vector<double> latency, cpu;
  search::SearchStats stats;
  for (const Query& query : queries) {
    search::SearchOptions options = exact;
    options.exclude = query.exclude;
    const auto start = Clock::now();
    const double cpu_start = ThreadCpuMilliseconds();
    auto hits = index.Search({query.clip.histogram, query.clip.features, query.clip.symbols},
                             options, &stats);
    cpu.push_back(ThreadCpuMilliseconds() - cpu_start);
    latency.push_back(Milliseconds(Clock::now() - start));
    exact_hits.push_back(hits.ok() ? *std::move(hits) : std::vector<search::SearchHit>());
  }
  const double screened = static_cast<double>(stats.screened);
  std::printf(
      "exact (k %d, band %.2f, %d thread%s): p50 %.2f ms, p99 %.2f ms, max %.2f ms over %zu "
      "queries; calling thread's CPU p50 %.2f ms, p99 %.2f ms\n",
      flags.k, flags.band, flags.threads, flags.threads == 1 ? "" : "s", Percentile(latency, 0.5),
      Percentile(latency, 0.99), Percentile(latency, 1.0), queries.size(), Percentile(cpu, 0.5),
      Percentile(cpu, 0.99));
  std::printf(
      "  of every clip screened: %.2f%% dropped by segment summaries, %.3f%% by the "
      "single-precision DTW screen, %.3f%% by abandoned exact DTW, %.3f%% DTW in full (%.1f per "
      "query)\n",
      100 * stats.pruned_by_summary / screened, 100 * stats.dropped_by_screen / screened,
      100 * stats.abandoned / screened, 100 * stats.computed / screened,
      static_cast<double>(stats.computed) / queries.size());

  // Brute force: every clip's DTW, the same answers expected.
  std::vector<double> brute_latency, brute_cpu;
  int mismatches = 0;
  const int brute = std::min<int>(flags.brute_force_queries, static_cast<int>(queries.size()));
  for (int q = 0; q < brute; ++q) {
    const Query& query = queries[q];
    const auto start = Clock::now();
    const double cpu_start = ThreadCpuMilliseconds();
    std::vector<std::pair<double, std::int64_t>> all;
    all.reserve(size);
    for (std::int64_t id = 1; id <= size; ++id) {
      if (query.exclude == id) continue;
      const auto clip = index.Find(id);
      all.emplace_back(
          DtwDistance(std::span<const FeaturePoint>(query.clip.features),
                      std::span<const FeaturePoint>(clip->features), {.band_fraction = flags.band}),
          id);
    }
    std::partial_sort(all.begin(), all.begin() + flags.k, all.end());
    brute_cpu.push_back(ThreadCpuMilliseconds() - cpu_start);
    brute_latency.push_back(Milliseconds(Clock::now() - start));
    for (int r = 0; r < flags.k; ++r) {
      if (exact_hits[q][r].clip->clip_id != all[r].second ||
          exact_hits[q][r].distance != all[r].first) {
        ++mismatches;
      }
    }
  }
  // Both over the same queries.
  if (brute > 0) {
    std::vector<double> exact_cpu(cpu.begin(), cpu.begin() + brute);
    std::printf(
        "brute force (one thread): p50 %.1f ms, CPU %.1f ms over %d queries; on those, exact "
        "search uses %.1fx less CPU at p50; %d of %d results differ\n",
        Percentile(brute_latency, 0.5), Percentile(brute_cpu, 0.5), brute,
        Percentile(brute_cpu, 0.5) / Percentile(exact_cpu, 0.5), mismatches, brute * flags.k);
  }

  for (int candidates : flags.candidates) {
    search::SearchOptions approximate = exact;
    approximate.candidates = candidates;
    std::vector<double> approximate_latency;
    double recall1 = 0, recall10 = 0;
    for (std::size_t q = 0; q < queries.size(); ++q) {
      search::SearchOptions options = approximate;
      options.exclude = queries[q].exclude;
      const auto& clip = queries[q].clip;
      const auto start = Clock::now();
      auto hits = index.Search({clip.histogram, clip.features, clip.symbols}, options);
      approximate_latency.push_back(Milliseconds(Clock::now() - start));
      const auto& truth = exact_hits[q];
      if (!hits.ok() || truth.empty()) continue;
      recall1 += !hits->empty() && hits->front().clip->clip_id == truth.front().clip->clip_id;
      int found = 0;
      for (const auto& want : truth) {
        for (const auto& got : *hits) found += got.clip->clip_id == want.clip->clip_id;
      }
      recall10 += static_cast<double>(found) / truth.size();
    }
    std::printf(
        "approximate, %d candidates: p50 %.3f ms, p99 %.3f ms, recall@1 %.3f, recall@%d %.3f\n",
        candidates, Percentile(approximate_latency, 0.5), Percentile(approximate_latency, 0.99),
        recall1 / queries.size(), flags.k, recall10 / queries.size());
  }

  search::SearchOptions histogram = exact;
  histogram.rerank = search::Rerank::kNone;
  std::vector<double> histogram_latency;
  for (const Query& query : queries) {
    search::SearchOptions options = histogram;
    options.exclude = query.exclude;
    const auto start = Clock::now();
    (void)index.Search({query.clip.histogram, query.clip.features, query.clip.symbols}, options);
    histogram_latency.push_back(Milliseconds(Clock::now() - start));
  }
  std::printf("histogram only: p50 %.3f ms, p99 %.3f ms\n", Percentile(histogram_latency, 0.5),
              Percentile(histogram_latency, 0.99));
}

// 20 real clips once, the rest of the database altered copies of the other clips; a 60 fps,
// 0.5 degree-noise re-recording of each of the 20 must find its original first.
void RunDistractors(const Flags& flags, const std::vector<tools::LoadedClip>& loaded,
                    const std::map<std::string, Skeleton>& skeletons, const Codebook& codebook) {
  constexpr int kOriginals = 20;
  if (loaded.size() <= kOriginals) return;
  std::mt19937_64 random(flags.seed + 11);
  std::vector<std::size_t> order(loaded.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), random);
  std::vector<tools::RealClip> originals;
  for (int i = 0; i < kOriginals; ++i) {
    const tools::LoadedClip& clip = loaded[order[i]];
    originals.push_back(
        {clip.listing.clip, &clip.motion, &skeletons.at(clip.listing.skeleton), clip.features});
  }
  std::vector<FeatureMatrix> others;
  for (std::size_t i = kOriginals; i < order.size(); ++i) {
    others.push_back(loaded[order[i]].features);
  }
  for (int size : flags.distractor_sizes) {
    tools::DistractorOptions options;
    options.database_size = size;
    options.search.band_fraction = flags.band;
    options.search.threads = flags.threads;
    options.seed = flags.seed + size;
    auto outcome = tools::RunDistractorCheck(originals, others, codebook, options);
    if (!outcome.ok()) {
      std::printf("distractors: %s\n", outcome.status().ToString().c_str());
      return;
    }
    std::printf(
        "distractors, %d clips: %d of %d re-recordings find their original first (exact, "
        "p50 %.2f ms)\n",
        size, outcome->found, outcome->queries, Percentile(outcome->milliseconds, 0.5));
  }
}

int Run(const Flags& flags) {
  auto codebook = ReadCodebookFile(flags.codebook);
  if (!codebook.ok()) {
    std::fprintf(stderr, "%s\n", codebook.status().ToString().c_str());
    return 1;
  }
  auto listed = tools::ListAmcFolder(flags.cmu_dir, flags.fallback_skeleton);
  if (!listed.ok()) {
    std::fprintf(stderr, "%s\n", listed.status().ToString().c_str());
    return 1;
  }
  tools::LoadOptions load;
  load.features = codebook->features();
  load.keep_motion = true;
  auto loaded = tools::LoadClips(flags.cmu_dir, *listed, load);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.status().ToString().c_str());
    return 1;
  }
  std::map<std::string, Skeleton> skeletons;
  std::vector<FeatureMatrix> sources;
  std::vector<double> lengths;
  for (const tools::LoadedClip& clip : *loaded) {
    if (!skeletons.contains(clip.listing.skeleton)) {
      auto skeleton = ReadAsfFile(flags.cmu_dir + "/" + clip.listing.skeleton);
      if (!skeleton.ok()) return 1;
      skeletons.emplace(clip.listing.skeleton, *std::move(skeleton));
    }
    sources.push_back(clip.features);
    lengths.push_back(static_cast<double>(clip.features.rows()));
  }
  std::printf("%zu source clips from %s\n", sources.size(), flags.cmu_dir.c_str());
  PrintLengths("source clips", lengths);
  for (int size : flags.clips) RunSize(size, flags, sources, *codebook);
  std::printf("\n");
  RunDistractors(flags, *loaded, skeletons, *codebook);
  return 0;
}

// "1000,10000" as integers of at least `min`; exits 2 (after saying why) on anything else.
std::vector<int> ParseListOrExit(const std::string& flag, const std::string& text, int min) {
  std::vector<int> values;
  for (absl::string_view item : absl::StrSplit(text, ',')) {
    int value = 0;
    if (!absl::SimpleAtoi(item, &value) || value < min) {
      std::fprintf(stderr, "search_benchmark: %s: expected integers of at least %d, got \"%s\"\n",
                   flag.c_str(), min, std::string(item).c_str());
      std::exit(2);
    }
    values.push_back(value);
  }
  return values;
}

Flags ParseFlags(int argc, char** argv) {
  Flags flags;
  std::string clips = "10000,100000", candidates = "16,64,256",
              distractor_sizes = "1000,10000,100000";
  CommandLine line(
      "search_benchmark [--clips N,N,...] [--queries N] [--threads N] [--cmu-dir DIR] ...",
      "Exact and approximate DTW search over an in-process index of clips made from real ones, "
      "beside brute-force DTW in the same run.");
  CLI::App& app = line.app();
  AddText(app, "--clips", &clips, "N,N,...", "database sizes");
  AddInteger(app, "--queries", &flags.queries, 1, 100000, "N", "queries per size");
  AddInteger(app, "--brute-force-queries", &flags.brute_force_queries, 0, 100000, "N",
             "queries also answered by brute force");
  AddInteger(app, "--k", &flags.k, 1, search::kMaxK, "K", "neighbours per query");
  AddNumber(app, "--band", &flags.band, 0, 1, "FRACTION", "DTW band");
  AddInteger(app, "--threads", &flags.threads, 1, 64, "N", "threads per exact search");
  AddText(app, "--candidates", &candidates, "N,N,...", "approximate modes measured");
  AddText(app, "--distractor-sizes", &distractor_sizes, "N,N,...",
          "database sizes of the distractor check");
  AddText(app, "--cmu-dir", &flags.cmu_dir, "DIR",
          "folder of ASF/AMC clips the database is made from");
  AddText(app, "--fallback-skeleton", &flags.fallback_skeleton, "FILE.asf",
          "skeleton for clips whose subject has none in --cmu-dir");
  AddText(app, "--codebook", &flags.codebook, "FILE", "codebook file");
  AddInteger(app, "--seed", &flags.seed, 0, UINT64_MAX, "N", "corpus seed");
  if (std::optional<int> exit_status = line.ParseMain(argc, argv)) std::exit(*exit_status);
  flags.clips = ParseListOrExit("--clips", clips, 1);
  flags.candidates = ParseListOrExit("--candidates", candidates, 1);
  flags.distractor_sizes = ParseListOrExit("--distractor-sizes", distractor_sizes, 21);
  return flags;
}

}  // namespace
}  // namespace motionq

int main(int argc, char** argv) { return motionq::Run(motionq::ParseFlags(argc, argv)); }
