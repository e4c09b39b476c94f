// Throughput of the BVH reader: MB/s of BVH text and frames/s, beside the AMC reader on the same
// motion as the baseline.
//
// Reads every .bvh in MOTIONQ_SHARED_DATA_DIR/bvh when that folder exists (cgspeed's CMU 01_01,
// 2,752 frames of 96 channels), else the excerpts shipped in tests/data/bvh. The baseline is
// 01_01.amc with 01.asf from the same place: the same trial as AMC text. Texts are loaded into
// memory first, so the figures measure parsing, not the disk; the ReadBvhFile case adds the
// (page-cached) file reads. Rates are per CPU second, so that other load on a shared machine does
// not distort them.
//
// ParseBvh and ReadBvhFile know the text's size and allocate the frame matrix once; the chunked
// case, like an upload, does not, so the matrix grows, and under glibc's default malloc every
// growth faults in fresh pages. motionq-server sets malloc to keep such blocks (see
// server/process_tuning.h); to measure the chunked case as the server runs it:
//   export
//   GLIBC_TUNABLES=glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=134217728
//   build/bin/bvh_reader_benchmark
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/amc_reader.h"
#include "core/asf_reader.h"
#include "core/bvh_reader.h"
#include "util/file.h"

namespace motionq {
namespace {

struct Corpus {
  std::string folder;
  std::vector<std::string> paths;
  std::vector<std::string> texts;
  std::size_t bytes = 0;
  long frames = 0;
  // The baseline: the same trial as AMC.
  Skeleton amc_skeleton;
  std::string amc_text;
  long amc_frames = 0;
};

[[noreturn]] void Die(const std::string& message) {
  std::fprintf(stderr, "bvh_reader_benchmark: %s\n", message.c_str());
  std::exit(1);
}

std::string ReadOrDie(const std::filesystem::path& path) {
  absl::StatusOr<std::string> text = ReadFile(path.string());
  if (!text.ok()) Die(text.status().ToString());
  return *std::move(text);
}

Corpus LoadCorpus() {
  Corpus corpus;
  namespace fs = std::filesystem;
  const fs::path shared = fs::path(MOTIONQ_SHARED_DATA_DIR);
  const bool have_shared = fs::is_directory(shared / "bvh");
  corpus.folder = have_shared ? (shared / "bvh").string() : MOTIONQ_TEST_DATA_DIR "/bvh";
  for (const auto& entry : fs::directory_iterator(corpus.folder)) {
    if (entry.path().extension() == ".bvh") corpus.paths.push_back(entry.path().string());
  }
  std::sort(corpus.paths.begin(), corpus.paths.end());
  if (corpus.paths.empty()) Die("no .bvh files in " + corpus.folder);
  for (const std::string& path : corpus.paths) {
    corpus.texts.push_back(ReadOrDie(path));
    absl::StatusOr<BvhClip> clip = ParseBvh(corpus.texts.back());
    if (!clip.ok()) Die(clip.status().ToString());
    corpus.bytes += corpus.texts.back().size();
    corpus.frames += clip->motion.frame_count();
  }
  const fs::path amc_folder = have_shared ? shared / "cmu" : fs::path(corpus.folder);
  absl::StatusOr<Skeleton> skeleton = ReadAsfFile((amc_folder / "01.asf").string());
  if (!skeleton.ok()) Die(skeleton.status().ToString());
  corpus.amc_skeleton = *std::move(skeleton);
  corpus.amc_text = ReadOrDie(amc_folder / "01_01.amc");
  absl::StatusOr<Motion> motion = ParseAmc(corpus.amc_text, corpus.amc_skeleton);
  if (!motion.ok()) Die(motion.status().ToString());
  corpus.amc_frames = motion->frame_count();
  return corpus;
}

const Corpus& TheCorpus() {
  static const Corpus* corpus = new Corpus(LoadCorpus());
  return *corpus;
}

void ReportThroughput(benchmark::State& state, std::size_t bytes, long frames,
                      const std::string& label) {
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations() * frames),
                                                  benchmark::Counter::kIsRate);
  state.SetLabel(label);
}

// The whole text in one call.
void BM_ParseBvh(benchmark::State& state) {
  const Corpus& corpus = TheCorpus();
  for (auto _ : state) {
    for (const std::string& text : corpus.texts) {
      absl::StatusOr<BvhClip> clip = ParseBvh(text);
      benchmark::DoNotOptimize(clip);
    }
  }
  ReportThroughput(state, corpus.bytes, corpus.frames, corpus.folder);
}
BENCHMARK(BM_ParseBvh)->Unit(benchmark::kMillisecond);

// Chunks of state.range(0) bytes, as an upload stream delivers them.
void BM_BvhReaderChunked(benchmark::State& state) {
  const Corpus& corpus = TheCorpus();
  const std::size_t chunk = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    for (const std::string& text : corpus.texts) {
      BvhReader reader;
      for (std::size_t pos = 0; pos < text.size(); pos += chunk) {
        if (!reader.Feed(std::string_view(text).substr(pos, chunk)).ok()) {
          state.SkipWithError("Feed failed");
        }
      }
      absl::StatusOr<BvhClip> clip = reader.Finish();
      benchmark::DoNotOptimize(clip);
    }
  }
  ReportThroughput(state, corpus.bytes, corpus.frames, corpus.folder);
}
BENCHMARK(BM_BvhReaderChunked)->Arg(4096)->Arg(64 << 10)->Unit(benchmark::kMillisecond);

// From the (page-cached) files, streamed in chunks.
void BM_ReadBvhFile(benchmark::State& state) {
  const Corpus& corpus = TheCorpus();
  for (auto _ : state) {
    for (const std::string& path : corpus.paths) {
      absl::StatusOr<BvhClip> clip = ReadBvhFile(path);
      benchmark::DoNotOptimize(clip);
    }
  }
  ReportThroughput(state, corpus.bytes, corpus.frames, corpus.folder);
}
BENCHMARK(BM_ReadBvhFile)->Unit(benchmark::kMillisecond);

// The baseline: the AMC reader on the same trial.
void BM_ParseAmcSameTrial(benchmark::State& state) {
  const Corpus& corpus = TheCorpus();
  for (auto _ : state) {
    absl::StatusOr<Motion> motion = ParseAmc(corpus.amc_text, corpus.amc_skeleton);
    benchmark::DoNotOptimize(motion);
  }
  ReportThroughput(state, corpus.amc_text.size(), corpus.amc_frames, "01_01.amc");
}
BENCHMARK(BM_ParseAmcSameTrial)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace motionq

BENCHMARK_MAIN();
