// segment_search_benchmark: segment search (subsequence DTW, search/subsequence_search.h) over
// hours of stored motion, in process on one thread, against the exhaustive search in the same
// run.
//
// The database is made by tools/motion_corpus.h from real clips (default: the CMU clips beside
// the checkout) until it holds --hours of motion at the codebook's stride, normalised by the
// shipped default codebook. A query is a --query-seconds piece of a stored clip, time-warped
// and given noise as a second recording would be (MotionCorpus::Alter).
//
//   bounded     FindSegments, k 10, 10 matches per clip at most: p50 / p99 CPU time, and the
//               share of clips, starts and DTW cells the bounds and early abandoning remove
//   exhaustive  every start of every clip followed in full, on the first --exhaustive-queries
//               queries, with a check that both return the same matches
//   found       how often the piece's own place is among the matches (start within 0.25 s)
//
//   segment_search_benchmark [--hours 10] [--queries 50] [--query-seconds 3] ... (--help)
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "bench/measurements.h"
#include "core/codebook_file.h"
#include "search/internal/subsequence_dtw.h"
#include "search/subsequence_search.h"
#include "tools/motion_corpus.h"
#include "util/command_line.h"
#include "util/status.h"

namespace motionq {
namespace {

struct Flags {
  double hours = 10;
  int queries = 50;
  int exhaustive_queries = 3;
  double query_seconds = 3;
  int k = 10;
  double band = search::kDefaultBand;
  std::string cmu_dir = std::string(MOTIONQ_SHARED_DATA_DIR) + "/cmu";
  std::string fallback_skeleton = "07.asf";
  std::string codebook = std::string(MOTIONQ_SOURCE_DIR) + "/data/default_codebook.pb";
  std::uint64_t seed = 1;
};

struct Query {
  std::vector<FeaturePoint> features;
  std::int64_t clip_id;  // where the piece was taken from
  int first_window;
};

int Run(const Flags& flags) {
  absl::StatusOr<Codebook> codebook = ReadCodebookFile(flags.codebook);
  absl::StatusOr<std::vector<FeatureMatrix>> sources =
      codebook.ok()
          ? tools::LoadSourceFeatures(flags.cmu_dir, flags.fallback_skeleton, codebook->features())
          : codebook.status();
  if (!sources.ok()) {
    std::fprintf(stderr, "segment_search_benchmark: %s\n", sources.status().ToString().c_str());
    return 1;
  }

  const double stride = codebook->features().stride_seconds;
  const std::int64_t target = static_cast<std::int64_t>(flags.hours * 3600 / stride);
  tools::MotionCorpus corpus(*sources, flags.seed);
  std::vector<std::shared_ptr<const search::IndexedClipInfo>> clips;
  std::vector<FeatureMatrix> raw;
  std::int64_t windows = 0;
  while (windows < target) {
    tools::CorpusClip made = corpus.Next();
    search::IndexedClipInfo clip;
    clip.clip_id = static_cast<std::int64_t>(clips.size()) + 1;
    clip.name = made.name;
    clip.features = search::ToFeaturePoints(codebook->Normalise(made.features));
    windows += static_cast<std::int64_t>(clip.features.size());
    raw.push_back(std::move(made.features));
    clips.push_back(std::make_shared<const search::IndexedClipInfo>(std::move(clip)));
  }
  std::printf("%zu source clips; database: %zu clips, %lld windows (%.1f h at %.3f s stride)\n",
              sources->size(), clips.size(), static_cast<long long>(windows),
              windows * stride / 3600, stride);

  const int piece = std::max(1, static_cast<int>(std::lround(flags.query_seconds / stride)));
  std::mt19937_64 random(flags.seed + 3);
  std::vector<Query> queries;
  while (static_cast<int>(queries.size()) < flags.queries) {
    const std::size_t c = random() % clips.size();
    const int rows = static_cast<int>(raw[c].rows());
    if (rows < piece) continue;
    const int first = static_cast<int>(random() % (rows - piece + 1));
    const FeatureMatrix altered = corpus.Alter(raw[c].middleRows(first, piece));
    queries.push_back(
        {search::ToFeaturePoints(codebook->Normalise(altered)), clips[c]->clip_id, first});
  }

  search::SegmentSearchOptions options;
  options.k = flags.k;
  options.band_fraction = flags.band;
  std::vector<double> cpu;
  std::vector<std::vector<search::SegmentMatch>> results;
  search::SegmentSearchStats stats;
  int found = 0;
  const int tolerance = static_cast<int>(std::lround(0.25 / stride));
  for (const Query& query : queries) {
    search::SearchQuery search_query;
    search_query.features = query.features;
    const double start = bench::ThreadCpuMilliseconds();
    auto matches = search::FindSegments(search_query, clips, options, &stats);
    cpu.push_back(bench::ThreadCpuMilliseconds() - start);
    if (!matches.ok()) {
      std::fprintf(stderr, "%s\n", matches.status().ToString().c_str());
      return 1;
    }
    found += std::any_of(matches->begin(), matches->end(), [&](const search::SegmentMatch& m) {
      return m.clip->clip_id == query.clip_id &&
             std::abs(m.first_window - query.first_window) <= tolerance;
    });
    results.push_back(*std::move(matches));
  }
  const double n = static_cast<double>(queries.size());
  std::printf(
      "bounded (query %d windows, k %d, band %.2f, one thread): CPU p50 %.2f ms, p99 %.2f ms, "
      "max %.2f ms over %zu queries\n",
      piece, flags.k, flags.band, bench::Percentile(cpu, 0.5), bench::Percentile(cpu, 0.99),
      bench::Percentile(cpu, 1.0), queries.size());
  std::printf(
      "  removed by the bounds: %.1f%% of clips (nearest-point bound), %.1f%% of the starts "
      "left (blocks' nearest-point bound and reverse pass); DTW cells computed %.2f%% of the "
      "exhaustive search's (%.0f vs %.0f per query)\n",
      100.0 * stats.clips_pruned / stats.clips, 100.0 * stats.starts_pruned / stats.starts,
      100.0 * stats.cells / stats.exhaustive_cells, stats.cells / n, stats.exhaustive_cells / n);
  std::printf("  the piece's own place among the matches (start within 0.25 s): %d of %zu\n", found,
              queries.size());

  std::vector<double> exhaustive_cpu, same_queries_cpu;
  int differ = 0;
  const int exhaustive = std::min<int>(flags.exhaustive_queries, static_cast<int>(queries.size()));
  for (int q = 0; q < exhaustive; ++q) {
    search::SearchQuery search_query;
    search_query.features = queries[q].features;
    const double start = bench::ThreadCpuMilliseconds();
    const std::vector<search::SegmentMatch> all = search::internal::SearchSegments(
        search_query, clips, options, search::internal::Pruning::kExhaustive, nullptr);
    exhaustive_cpu.push_back(bench::ThreadCpuMilliseconds() - start);
    same_queries_cpu.push_back(cpu[q]);
    const auto& bounded = results[q];
    differ += all.size() != bounded.size();
    for (std::size_t r = 0; r < std::min(all.size(), bounded.size()); ++r) {
      differ += all[r].clip != bounded[r].clip || all[r].first_window != bounded[r].first_window ||
                all[r].last_window != bounded[r].last_window ||
                all[r].distance != bounded[r].distance;
    }
  }
  if (exhaustive > 0) {
    std::printf(
        "exhaustive (one thread): CPU p50 %.1f ms over %d queries; on those the bounded search "
        "takes %.1fx less CPU at p50; %d of their matches differ\n",
        bench::Percentile(exhaustive_cpu, 0.5), exhaustive,
        bench::Percentile(exhaustive_cpu, 0.5) / bench::Percentile(same_queries_cpu, 0.5), differ);
  }
  return 0;
}

Flags ParseFlags(int argc, char** argv) {
  Flags flags;
  CommandLine line(
      "segment_search_benchmark [--hours H] [--queries N] [--query-seconds S] [--cmu-dir DIR] ...",
      "Segment search over hours of stored motion made from real clips, beside the exhaustive "
      "search in the same run.");
  CLI::App& app = line.app();
  AddNumber(app, "--hours", &flags.hours, 0.01, 1000, "H", "stored motion");
  AddInteger(app, "--queries", &flags.queries, 1, 100000, "N", "queries");
  AddInteger(app, "--exhaustive-queries", &flags.exhaustive_queries, 0, 100000, "N",
             "queries also answered by the exhaustive search");
  AddNumber(app, "--query-seconds", &flags.query_seconds, 0.125, 60, "S", "query length");
  AddInteger(app, "--k", &flags.k, 1, search::kMaxK, "K", "matches per query");
  AddNumber(app, "--band", &flags.band, 0, 1, "FRACTION", "DTW band");
  AddText(app, "--cmu-dir", &flags.cmu_dir, "DIR",
          "folder of ASF/AMC clips the database is made from");
  AddText(app, "--fallback-skeleton", &flags.fallback_skeleton, "FILE.asf",
          "skeleton for clips whose subject has none in --cmu-dir");
  AddText(app, "--codebook", &flags.codebook, "FILE", "codebook file");
  AddInteger(app, "--seed", &flags.seed, 0, UINT64_MAX, "N", "corpus seed");
  if (std::optional<int> exit_status = line.ParseMain(argc, argv)) std::exit(*exit_status);
  return flags;
}

}  // namespace
}  // namespace motionq

int main(int argc, char** argv) { return motionq::Run(motionq::ParseFlags(argc, argv)); }
