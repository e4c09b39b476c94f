// Throughput of the AMC reader on real CMU clips: MB/s of AMC text and frames/s.
//
// Reads every clip in MOTIONQ_SHARED_DATA_DIR/cmu (with its subject's ASF, or 07.asf for
// subjects without one) when that folder exists, else the clips shipped in tests/data. The
// texts are loaded into memory first, so the figures measure parsing, not the disk; the
// ReadAmcFile case adds the (page-cached) file reads. Rates are per CPU second, so that other
// load on a shared machine does not distort them.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "util/file.h"

namespace motionq {
namespace {

struct Clip {
  std::string path;
  std::string text;
  const Skeleton* skeleton = nullptr;
};

struct Corpus {
  std::string folder;
  std::map<std::string, Skeleton> skeletons;  // by ASF path; map nodes keep addresses stable
  std::vector<Clip> clips;
  std::size_t bytes = 0;
  long frames = 0;
};

[[noreturn]] void Die(const std::string& message) {
  std::fprintf(stderr, "amc_reader_benchmark: %s\n", message.c_str());
  std::exit(1);
}

// "07_01.amc" -> "07.asf" beside it; falls back to 07.asf (CMU subjects 08 and 141 have none).
std::filesystem::path SkeletonFor(const std::filesystem::path& amc) {
  const std::string stem = amc.stem().string();
  std::filesystem::path own = amc.parent_path() / (stem.substr(0, stem.find('_')) + ".asf");
  return std::filesystem::exists(own) ? own : amc.parent_path() / "07.asf";
}

Corpus LoadCorpus() {
  Corpus corpus;
  const std::filesystem::path shared = std::filesystem::path(MOTIONQ_SHARED_DATA_DIR) / "cmu";
  corpus.folder = std::filesystem::is_directory(shared) ? shared.string() : MOTIONQ_TEST_DATA_DIR;
  std::vector<std::filesystem::path> paths;
  for (const auto& entry : std::filesystem::directory_iterator(corpus.folder)) {
    if (entry.path().extension() == ".amc") paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) Die("no .amc files in " + corpus.folder);
  for (const std::filesystem::path& amc : paths) {
    const std::string asf = SkeletonFor(amc).string();
    auto it = corpus.skeletons.find(asf);
    if (it == corpus.skeletons.end()) {
      absl::StatusOr<Skeleton> skeleton = ReadAsfFile(asf);
      if (!skeleton.ok()) Die(skeleton.status().ToString());
      it = corpus.skeletons.emplace(asf, *std::move(skeleton)).first;
    }
    absl::StatusOr<std::string> text = ReadFile(amc.string(), 1u << 30);
    if (!text.ok()) Die(text.status().ToString());
    Clip clip{amc.string(), *std::move(text), &it->second};
    absl::StatusOr<Motion> motion = ParseAmc(clip.text, *clip.skeleton);
    if (!motion.ok()) Die(motion.status().ToString());
    corpus.bytes += clip.text.size();
    corpus.frames += motion->frame_count();
    corpus.clips.push_back(std::move(clip));
  }
  return corpus;
}

const Corpus& TheCorpus() {
  static const Corpus* corpus = new Corpus(LoadCorpus());
  return *corpus;
}

void ReportThroughput(benchmark::State& state, const Corpus& corpus) {
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * corpus.bytes));
  state.counters["frames/s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * corpus.frames), benchmark::Counter::kIsRate);
  state.counters["clips"] = static_cast<double>(corpus.clips.size());
  state.SetLabel(corpus.folder);
}

// The whole text in one call.
void BM_ParseAmc(benchmark::State& state) {
  const Corpus& corpus = TheCorpus();
  for (auto _ : state) {
    for (const Clip& clip : corpus.clips) {
      absl::StatusOr<Motion> motion = ParseAmc(clip.text, *clip.skeleton);
      benchmark::DoNotOptimize(motion);
    }
  }
  ReportThroughput(state, corpus);
}
BENCHMARK(BM_ParseAmc)->Unit(benchmark::kMillisecond);

// Chunks of state.range(0) bytes, as an upload stream delivers them.
void BM_AmcReaderChunked(benchmark::State& state) {
  const Corpus& corpus = TheCorpus();
  const std::size_t chunk = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    for (const Clip& clip : corpus.clips) {
      AmcReader reader(*clip.skeleton);
      std::string_view text = clip.text;
      for (std::size_t pos = 0; pos < text.size(); pos += chunk) {
        if (!reader.Feed(text.substr(pos, chunk)).ok()) state.SkipWithError("Feed failed");
      }
      absl::StatusOr<Motion> motion = reader.Finish();
      benchmark::DoNotOptimize(motion);
    }
  }
  ReportThroughput(state, corpus);
}
BENCHMARK(BM_AmcReaderChunked)->Arg(4096)->Arg(64 << 10)->Unit(benchmark::kMillisecond);

// From the (page-cached) files, streamed in chunks.
void BM_ReadAmcFile(benchmark::State& state) {
  const Corpus& corpus = TheCorpus();
  for (auto _ : state) {
    for (const Clip& clip : corpus.clips) {
      absl::StatusOr<Motion> motion = ReadAmcFile(clip.path, *clip.skeleton);
      benchmark::DoNotOptimize(motion);
    }
  }
  ReportThroughput(state, corpus);
}
BENCHMARK(BM_ReadAmcFile)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace motionq

BENCHMARK_MAIN();
