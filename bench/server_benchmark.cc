// motionq-server over loopback, every figure beside a trivial echo RPC measured in the same run
// (the grpc.health.v1 Check call: no work, no storage, same server, same interceptor).
//
//   build-*/bin/server_benchmark [--clips 100000] [--seconds 3] [--latency-calls 5000]
//                                [--db-dir /dev/shm] [--retain-raw on|off]
//
// Set-up (untimed): a MotionqServer in this process over a fresh database in --db-dir (tmpfs
// by default, so the 100,000 one-transaction-each PutClip calls of the set-up do not wait on
// fsync), filled through storage::MotionStore with clips made from the real clips of --cmu-dir
// (tools/motion_corpus.h: whole clips, sub-ranges and concatenations, time-warped and noisy, so
// lengths and feature structure follow real data), quantized under the default codebook, then
// the server's index is reloaded as a server start does.
//
// Measured:
//   engine      MotionEngine::SearchById called in-process (no gRPC): p50 / p99, every mode.
//   latency     one client thread, sequential calls: p50 / p99 of echo, SearchById with
//               histogram ranking only (RERANK_NONE), approximate (16 profile candidates
//               ranked by DTW) and exact DTW (the default, over --latency-calls / 50 calls);
//               random query ids. Measured in blocks of calls, the kinds taking turns (one
//               block per kind per round).
//   throughput  4 and 8 client threads, calls per second of the same three, in rounds of about
//               a second (--seconds rounds, kinds taking turns); the median round. Beside it the
//               process CPU time per call at 8 threads (server and clients together): steadier
//               than calls per second on a VM whose idle and stolen time vary between runs.
//   segments    FindSegments of 3 s of a random stored clip (top 10 over the database), in
//               process and over gRPC, beside echo in the same blocks; --latency-calls / 20
//               calls each.
//   upload      UploadClip of a 10,000-frame clip (07_01.amc's frames looped and renumbered):
//               server time from the server's own per-RPC log line, and client round trip;
//               median of 5 uploads.
//   start       motionq-server (beside this binary) started on the same database, three times:
//               from launch to its "listening" line (the index is loaded by then), and its VmRSS
//               and VmHWM once serving; the median start.
//   memory      VmRSS and VmHWM of this process (server, index, clients) with every clip loaded.
//   metrics     the cost of --metrics-listen: a second server over the same database with the
//               /metrics endpoint and its per-call interceptor, the two taking turns: process
//               CPU per call of echo and histogram-only SearchById on one client thread in
//               blocks of 100 calls (--latency-calls / 50 blocks each), and at 8 threads in
//               rounds of 0.25 s; on minus off per pair, as median and mean, and as a ratio.
//   backup      Backup of the whole database while 2 client threads search (default mode):
//               time to the copy and to the last byte, and the searches' p50 / p99 during it
//               beside the same load just before.
//   export      ExportClip of a 40,000-frame clip over loopback: MB/s received (bytes dropped)
//               and MB/s into a verified file on --db-dir (motionq export's path).
#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <signal.h>
#include <spawn.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "bench/measurements.h"
#include "client/motionq_client.h"
#include "core/asf_reader.h"
#include "core/quantization.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "motionq/v1/ingest.grpc.pb.h"
#include "motionq/v1/query.grpc.pb.h"
#include "search/clip_index.h"
#include "search/subsequence_search.h"
#include "server/process_tuning.h"
#include "server/server.h"
#include "server/server_config.h"
#include "tools/motion_corpus.h"
#include "util/command_line.h"
#include "util/file.h"

namespace motionq::server {
namespace {

using bench::Percentile;
using bench::ProcStatusKb;

using Clock = std::chrono::steady_clock;

struct Flags {
  int clips = 100000;
  double seconds = 3;
  int latency_calls = 5000;
  std::string db_dir = "/dev/shm";
  bool retain_raw = true;
  std::string cmu_dir = std::string(MOTIONQ_SHARED_DATA_DIR) + "/cmu";
  std::string fallback_skeleton = "07.asf";
};

// The benchmark's flags; exits 2 on a bad one (after saying why) and 0 after --help.
Flags ParseFlags(int argc, char** argv) {
  Flags flags;
  CommandLine line(
      "server_benchmark [--clips N] [--seconds S] [--latency-calls N] [--db-dir DIR] "
      "[--retain-raw on|off]",
      "motionq-server over loopback with N stored clips, every figure beside a trivial echo "
      "RPC measured in the same run.");
  AddInteger(line.app(), "--clips", &flags.clips, 100, 10000000, "N", "stored clips");
  AddNumber(line.app(), "--seconds", &flags.seconds, 0.1, 3600, "S",
            "throughput rounds per kind (about a second each)");
  AddInteger(line.app(), "--latency-calls", &flags.latency_calls, 10, 10000000, "N",
             "sequential calls per kind for the latency figures");
  AddText(line.app(), "--db-dir", &flags.db_dir, "DIR", "where the database is made");
  AddOnOff(line.app(), "--retain-raw", &flags.retain_raw, "keep uploaded AMC bytes");
  AddText(line.app(), "--cmu-dir", &flags.cmu_dir, "DIR",
          "folder of ASF/AMC clips the stored clips are made from (tests/data when absent)");
  AddText(line.app(), "--fallback-skeleton", &flags.fallback_skeleton, "FILE.asf",
          "skeleton for clips whose subject has none in --cmu-dir");
  if (std::optional<int> exit_status = line.ParseMain(argc, argv)) std::exit(*exit_status);
  return flags;
}

// The file's contents; exits 1 (after saying why) when it cannot be read.
std::string ReadFileOrExit(const std::string& path) {
  absl::StatusOr<std::string> contents = ReadFile(path);
  if (!contents.ok()) {
    std::fprintf(stderr, "%s\n", std::string(contents.status().message()).c_str());
    std::exit(1);
  }
  return *std::move(contents);
}

void Check(const absl::Status& status, const char* what) {
  if (!status.ok()) {
    std::fprintf(stderr, "%s: %s\n", what, status.ToString().c_str());
    std::exit(1);
  }
}

// Clips made from real ones (tools/motion_corpus.h), quantized by the codebook as uploads are.
void Populate(engine::MotionEngine& engine, int clips, const std::string& asf,
              std::vector<FeatureMatrix> sources) {
  auto skeleton = ParseAsf(asf);
  Check(skeleton.status(), "ParseAsf");
  auto skeleton_id = engine.store().PutSkeleton({"bench", asf, engine::ChannelLayoutOf(*skeleton)});
  Check(skeleton_id.status(), "PutSkeleton");
  const auto codebook = engine.codebook();
  const FeatureConfig& config = codebook->codebook.features();
  tools::MotionCorpus corpus(std::move(sources), 11);
  const char* labels[] = {"walk", "run", "jump", "dance", "climb", "balance", "salsa", "kick"};
  const auto start = Clock::now();
  for (int i = 0; i < clips; ++i) {
    tools::CorpusClip made = corpus.Next();
    FeatureMatrix features = std::move(made.features);
    QuantizedClip quantized = QuantizeFeatures(codebook->codebook, features);
    storage::NewClip clip;
    clip.metadata.name = made.name;
    clip.metadata.label = labels[i % 8];
    clip.metadata.subject = std::to_string(i % 144);
    clip.metadata.fps = 120;
    clip.metadata.frame_count = static_cast<std::int64_t>(features.rows()) * 15 + 45;
    clip.metadata.skeleton_id = skeleton_id->id;
    auto amc = engine.store().EncodeAmc("stand-in AMC bytes of clip " + std::to_string(i));
    Check(amc.status(), "EncodeAmc");
    clip.amc = *std::move(amc);
    clip.features = std::move(features);
    clip.window_seconds = config.window_seconds;
    clip.stride_seconds = config.stride_seconds;
    clip.codebook_version = codebook->version;
    clip.quantization = storage::Quantization{quantized.runs, quantized.histogram};
    Check(engine.store().PutClip(clip).status(), "PutClip");
  }
  const auto stored = Clock::now();
  // What a server start on this database does: histograms, metadata and normalised features.
  Check(engine.ReloadIndex(), "ReloadIndex");
  std::printf("set-up: %d clips stored in %.1f s; index loaded in %.0f ms\n", clips,
              std::chrono::duration<double>(stored - start).count(),
              std::chrono::duration<double, std::milli>(Clock::now() - stored).count());
}

struct ServerProcessStart {
  double ready_ms = 0;
  double rss_mb = 0, hwm_mb = 0;
};

// Launches motionq-server on `db_path`, reads its log until the index summary it prints once
// serving, measures, and stops it. Exits when it cannot be started.
ServerProcessStart StartServerProcess(const std::string& db_path) {
  const std::string binary =
      (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "motionq-server").string();
  int log_pipe[2];
  if (pipe(log_pipe) != 0) std::exit(1);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, log_pipe[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, log_pipe[0]);
  std::vector<std::string> args = {binary, "--db", db_path, "--listen", "127.0.0.1:0"};
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const auto start = Clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(log_pipe[1]);
  if (spawned != 0) {
    std::fprintf(stderr, "cannot start %s: %s\n", binary.c_str(), std::strerror(spawned));
    std::exit(1);
  }
  ServerProcessStart measured;
  FILE* log = fdopen(log_pipe[0], "r");
  char line[4096];
  while (std::fgets(line, sizeof line, log) != nullptr) {
    if (measured.ready_ms == 0 && std::strstr(line, "listening on") != nullptr) {
      measured.ready_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    }
    if (std::strstr(line, "clips indexed") != nullptr) break;
  }
  measured.rss_mb = ProcStatusKb(pid, "VmRSS:") / 1024.0;
  measured.hwm_mb = ProcStatusKb(pid, "VmHWM:") / 1024.0;
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  std::fclose(log);
  if (measured.ready_ms == 0) {
    std::fprintf(stderr, "%s did not start on %s\n", binary.c_str(), db_path.c_str());
    std::exit(1);
  }
  return measured;
}

using Call = std::function<bool(std::mt19937&)>;

// grpc.health.v1 Check: the echo every figure stands beside.
Call EchoCall(grpc::health::v1::Health::Stub& health) {
  return [&health](std::mt19937&) {
    grpc::ClientContext context;
    grpc::health::v1::HealthCheckResponse response;
    return health.Check(&context, grpc::health::v1::HealthCheckRequest(), &response).ok();
  };
}

// SearchById of a random stored clip (ids 1..clip_count), top 10; `candidates` 0 is exact.
Call SearchCall(v1::QueryService::Stub& query, std::int64_t clip_count, v1::Rerank rerank,
                int candidates = 0) {
  return [&query, clip_count, rerank, candidates](std::mt19937& random) {
    grpc::ClientContext context;
    v1::SearchByIdRequest request;
    request.set_clip_id(std::uniform_int_distribution<std::int64_t>(1, clip_count)(random));
    request.mutable_options()->set_rerank(rerank);
    request.mutable_options()->set_rerank_candidates(candidates);
    v1::SearchResponse response;
    return query.SearchById(&context, request, &response).ok() && response.hits_size() == 10;
  };
}

// A 3 s part of a stored clip: the query of the segment-search figures.
struct SegmentQuery {
  std::int64_t clip_id = 0;
  double from_seconds = 0;
};
constexpr double kSegmentQuerySeconds = 3;

// Queries from every clip at least kSegmentQuerySeconds long, a random start in each.
std::vector<SegmentQuery> SegmentQueries(const search::ClipIndex& index, std::int64_t clip_count,
                                         double* stored_seconds) {
  std::mt19937 random(7);
  std::vector<SegmentQuery> queries;
  *stored_seconds = 0;
  for (std::int64_t id = 1; id <= clip_count; ++id) {
    const std::shared_ptr<const search::IndexedClipInfo> clip = index.Find(id);
    if (clip == nullptr || clip->fps <= 0) continue;
    const double seconds = static_cast<double>(clip->frame_count) / clip->fps;
    *stored_seconds += seconds;
    if (seconds < kSegmentQuerySeconds + 0.5) continue;
    queries.push_back(
        {id, std::uniform_real_distribution<double>(0, seconds - kSegmentQuerySeconds)(random)});
  }
  return queries;
}

// FindSegments of a random one of `queries`, top 10 over the database.
Call FindSegmentsCall(v1::QueryService::Stub& query, const std::vector<SegmentQuery>& queries) {
  return [&query, &queries](std::mt19937& random) {
    const SegmentQuery& chosen =
        queries[std::uniform_int_distribution<std::size_t>(0, queries.size() - 1)(random)];
    grpc::ClientContext context;
    v1::FindSegmentsRequest request;
    request.set_clip_id(chosen.clip_id);
    request.set_from_seconds(chosen.from_seconds);
    request.set_to_seconds(chosen.from_seconds + kSegmentQuerySeconds);
    request.mutable_options()->set_top_k(10);
    v1::FindSegmentsResponse response;
    return query.FindSegments(&context, request, &response).ok() && response.matches_size() > 0;
  };
}

struct Latency {
  double p50_us = 0;
  double p99_us = 0;
};

// `calls` sequential calls of each kind, in `rounds` blocks per kind taking turns: each kind
// sees its own steady state (back-to-back calls of one kind), and a busy spell of this shared
// machine falls on all kinds alike.
std::vector<Latency> MeasureLatencies(const std::vector<Call>& kinds, int calls, int rounds) {
  std::mt19937 random(5);
  std::vector<std::vector<double>> micros(kinds.size());
  for (int round = 0; round < rounds; ++round) {
    for (std::size_t kind = 0; kind < kinds.size(); ++kind) {
      const int block = calls / rounds;
      for (int i = 0; i < block / 10; ++i) kinds[kind](random);  // warm-up
      for (int i = 0; i < block; ++i) {
        const auto start = Clock::now();
        if (!kinds[kind](random)) {
          std::fprintf(stderr, "call failed\n");
          std::exit(1);
        }
        micros[kind].push_back(
            std::chrono::duration<double, std::micro>(Clock::now() - start).count());
      }
    }
  }
  std::vector<Latency> latencies;
  for (std::vector<double>& kind : micros) {
    std::sort(kind.begin(), kind.end());
    latencies.push_back({kind[kind.size() / 2], kind[kind.size() * 99 / 100]});
  }
  return latencies;
}

struct Throughput {
  double calls_per_second = 0;
  // CPU time of this whole process (server and client threads) per call: what a call costs on
  // the shared cores, idle time and the VM's stolen time excluded.
  double cpu_us_per_call = 0;
};

double ProcessCpuSeconds() {
  timespec now;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

Throughput MeasureThroughput(const Call& call, int threads, double seconds) {
  std::atomic<long> done{0};
  std::atomic<bool> failed{false};
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  std::vector<std::thread> workers;
  const auto start = Clock::now();
  const double start_cpu = ProcessCpuSeconds();
  for (int t = 0; t < threads; ++t) {
    workers.emplace_back([&, t] {
      std::mt19937 random(100 + t);
      long mine = 0;
      while (Clock::now() < end) {
        if (!call(random)) failed = true;
        ++mine;
      }
      done += mine;
    });
  }
  for (std::thread& worker : workers) worker.join();
  if (failed) {
    std::fprintf(stderr, "a call failed under load\n");
    std::exit(1);
  }
  const double calls = static_cast<double>(done);
  return {calls / std::chrono::duration<double>(Clock::now() - start).count(),
          (ProcessCpuSeconds() - start_cpu) * 1e6 / calls};
}

// 07_01.amc's header, then `frames` frames cycling through its own, renumbered from 1.
std::string LoopedClip(const std::string& amc, int frames) {
  std::vector<std::string> bodies;
  std::string header;
  std::istringstream in(amc);
  std::string line;
  std::string body;
  bool in_frames = false;
  while (std::getline(in, line)) {
    const bool number = !line.empty() && std::all_of(line.begin(), line.end(), [](char c) {
      return std::isdigit(static_cast<unsigned char>(c)) || c == '\r';
    });
    if (number) {
      if (in_frames) bodies.push_back(body);
      body.clear();
      in_frames = true;
    } else if (in_frames) {
      body += line + "\n";
    } else {
      header += line + "\n";
    }
  }
  if (in_frames) bodies.push_back(body);
  std::string out = header;
  for (int f = 0; f < frames; ++f) {
    out += std::to_string(f + 1) + "\n" + bodies[f % bodies.size()];
  }
  return out;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// Process CPU per call of `calls` sequential calls on one thread.
double SequentialCpuPerCall(const Call& call, std::mt19937& random, int calls) {
  const double start = ProcessCpuSeconds();
  for (int i = 0; i < calls; ++i) {
    if (!call(random)) {
      std::fprintf(stderr, "call failed\n");
      std::exit(1);
    }
  }
  return (ProcessCpuSeconds() - start) * 1e6 / calls;
}

// Median, and mean with its 95% confidence half-width, of paired differences.
void PrintDifferences(const std::string& label, const std::vector<double>& off,
                      const std::vector<double>& on) {
  std::vector<double> differences;
  double sum = 0;
  for (std::size_t i = 0; i < off.size(); ++i) {
    differences.push_back(on[i] - off[i]);
    sum += on[i] - off[i];
  }
  const double mean = sum / differences.size();
  double squares = 0;
  for (double d : differences) squares += (d - mean) * (d - mean);
  const double half_width =
      1.96 * std::sqrt(squares / (differences.size() - 1) / differences.size());
  std::printf("%-48s %9.1f %9.1f %9.2f %9.2f +- %.2f %7.3f\n", label.c_str(), Median(off),
              Median(on), Median(differences), mean, half_width, Median(on) / Median(off));
}

// What the metrics interceptor and endpoint cost per call: the same kinds of call against a
// server without metrics (`off`) and one with them (`on`), taking turns in short blocks (the
// order alternating too) so that both see the same spells of this shared machine; the
// difference is taken block by block.
void MeasureMetricsCost(const std::vector<std::pair<std::string, std::pair<Call, Call>>>& kinds,
                        int blocks, int calls_per_block, int rounds, double seconds_per_round) {
  std::printf(
      "\nmetrics on vs off: a second server over the same database with --metrics-listen; "
      "process CPU per call in us (server and client threads); on - off per pair of blocks\n");
  std::printf("%-48s %9s %9s %9s %19s %7s\n", "call", "off", "on", "median", "mean +- 95%",
              "on/off");
  for (const auto& [name, pair] : kinds) {
    const auto& [off, on] = pair;
    std::vector<double> sequential[2], threaded[2];
    std::mt19937 random(7);
    for (int block = 0; block < blocks; ++block) {
      for (int turn = 0; turn < 2; ++turn) {
        const int metrics = (block + turn) % 2;
        sequential[metrics].push_back(
            SequentialCpuPerCall(metrics ? on : off, random, calls_per_block));
      }
    }
    for (int round = 0; round < rounds; ++round) {
      for (int turn = 0; turn < 2; ++turn) {
        const int metrics = (round + turn) % 2;
        threaded[metrics].push_back(
            MeasureThroughput(metrics ? on : off, 8, seconds_per_round).cpu_us_per_call);
      }
    }
    PrintDifferences(absl::StrCat(name, ", 1 thread, ", blocks, " x ", calls_per_block),
                     sequential[0], sequential[1]);
    PrintDifferences(absl::StrCat(name, ", 8 threads, ", rounds, " rounds"), threaded[0],
                     threaded[1]);
  }
}

// Latencies (microseconds) of `threads` threads calling `call` until `stop`.
std::vector<double> LatenciesUntil(const Call& call, int threads, const std::atomic<bool>& stop) {
  std::vector<std::vector<double>> per_thread(threads);
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) {
    workers.emplace_back([&, t] {
      std::mt19937 random(300 + t);
      while (!stop) {
        const auto start = Clock::now();
        if (!call(random)) {
          std::fprintf(stderr, "a search failed\n");
          std::exit(1);
        }
        per_thread[t].push_back(
            std::chrono::duration<double, std::micro>(Clock::now() - start).count());
      }
    });
  }
  for (std::thread& worker : workers) worker.join();
  std::vector<double> all;
  for (const std::vector<double>& latencies : per_thread) {
    all.insert(all.end(), latencies.begin(), latencies.end());
  }
  return all;
}

// A backup streamed to a file while searches go on, beside the same searches just before.
void MeasureBackupWhileServing(v1::AdminService::Stub& admin, const Call& search,
                               const std::filesystem::path& file, std::int64_t clips) {
  constexpr int kThreads = 2;
  std::atomic<bool> stop{false};
  std::thread timer([&stop] {
    std::this_thread::sleep_for(std::chrono::seconds(3));
    stop = true;
  });
  const std::vector<double> before = LatenciesUntil(search, kThreads, stop);
  timer.join();

  stop = false;
  std::vector<double> during;
  std::thread searching([&] { during = LatenciesUntil(search, kThreads, stop); });
  grpc::ClientContext context;
  const auto start = Clock::now();
  auto reader = admin.Backup(&context, v1::BackupRequest());
  v1::BackupResponse message;
  std::ofstream out(file, std::ios::binary);
  double copy_seconds = 0;
  std::uint64_t bytes = 0, expected = 0, copied_clips = 0;
  while (reader->Read(&message)) {
    if (message.has_header()) {
      copy_seconds = std::chrono::duration<double>(Clock::now() - start).count();
      expected = message.header().size_bytes();
      copied_clips = message.header().clip_count();
    } else if (message.payload_case() == v1::BackupResponse::kChunk) {
      out.write(message.chunk().data(), static_cast<std::streamsize>(message.chunk().size()));
      bytes += message.chunk().size();
    }
  }
  const grpc::Status status = reader->Finish();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  stop = true;
  searching.join();
  out.close();
  std::filesystem::remove(file);
  if (!status.ok() || bytes != expected || copied_clips != static_cast<std::uint64_t>(clips)) {
    std::fprintf(stderr, "backup failed: %s (%llu of %llu bytes, %llu clips)\n",
                 status.error_message().c_str(), static_cast<unsigned long long>(bytes),
                 static_cast<unsigned long long>(expected),
                 static_cast<unsigned long long>(copied_clips));
    std::exit(1);
  }
  std::printf(
      "\nBackup of %lld clips while %d threads search (default mode), copy streamed to a file "
      "on the --db-dir\n",
      static_cast<long long>(clips), kThreads);
  std::printf("  %.1f MB in %.2f s (copy ready after %.2f s, %.0f MB/s overall)\n", bytes / 1e6,
              seconds, copy_seconds, bytes / 1e6 / seconds);
  std::printf("  searches before: %zu calls, p50 %.0f us, p99 %.0f us\n", before.size(),
              Percentile(before, 0.5), Percentile(before, 0.99));
  std::printf("  searches during: %zu calls, p50 %.0f us, p99 %.0f us\n", during.size(),
              Percentile(during, 0.5), Percentile(during, 0.99));
}

// Streams `amc` as an upload of `name`; exits on failure.
v1::UploadClipResponse UploadOrExit(v1::IngestService::Stub& ingest, const std::string& name,
                                    const std::string& asf, const std::string& amc) {
  grpc::ClientContext context;
  v1::UploadClipResponse response;
  auto writer = ingest.UploadClip(&context, &response);
  v1::UploadClipRequest request;
  request.mutable_metadata()->set_name(name);
  request.mutable_metadata()->set_asf_text(asf);
  writer->Write(request);
  constexpr std::size_t kChunk = 1 << 20;
  for (std::size_t at = 0; at < amc.size(); at += kChunk) {
    request.set_amc_chunk(amc.substr(at, kChunk));
    writer->Write(request);
  }
  writer->WritesDone();
  const grpc::Status status = writer->Finish();
  if (!status.ok()) {
    std::fprintf(stderr, "upload failed: %s\n", status.error_message().c_str());
    std::exit(1);
  }
  return response;
}

// Export throughput over loopback: the bytes dropped as they arrive, and written to a file
// through the client library (SHA-256, fsync, rename).
void MeasureExport(v1::IngestService::Stub& ingest, client::Client& client, std::int64_t clip_id,
                   std::size_t size, const std::filesystem::path& file, int repeats) {
  std::vector<double> dropped, written, cpu;
  for (int i = 0; i < repeats; ++i) {
    grpc::ClientContext context;
    v1::ExportClipRequest request;
    request.set_clip_id(clip_id);
    const double cpu_start = ProcessCpuSeconds();
    const auto start = Clock::now();
    auto reader = ingest.ExportClip(&context, request);
    v1::ExportClipResponse message;
    std::size_t bytes = 0;
    while (reader->Read(&message)) bytes += message.chunk().size();
    const grpc::Status status = reader->Finish();
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (!status.ok() || bytes != size) {
      std::fprintf(stderr, "export failed: %s\n", status.error_message().c_str());
      std::exit(1);
    }
    dropped.push_back(size / 1e6 / seconds);
    cpu.push_back((ProcessCpuSeconds() - cpu_start) / (size / 1e6) * 1e3);

    const auto file_start = Clock::now();
    Check(client.ExportClip(clip_id, v1::CLIP_FORMAT_UNSPECIFIED, file.string()).status(),
          "ExportClip to a file");
    written.push_back(size / 1e6 /
                      std::chrono::duration<double>(Clock::now() - file_start).count());
  }
  std::filesystem::remove(file);
  std::printf("\nExportClip of a %.1f MB clip over loopback (%d times, 1 MiB chunks)\n", size / 1e6,
              repeats);
  std::printf("  received and dropped: median %.0f MB/s (min %.0f, max %.0f), %.2f ms CPU per MB\n",
              Median(dropped), *std::min_element(dropped.begin(), dropped.end()),
              *std::max_element(dropped.begin(), dropped.end()), Median(cpu));
  std::printf("  into a verified file on the --db-dir: median %.0f MB/s (min %.0f, max %.0f)\n",
              Median(written), *std::min_element(written.begin(), written.end()),
              *std::max_element(written.begin(), written.end()));
}

int Run(const Flags& flags) {
  TuneProcessForServing();  // as motionq-server does
  const std::string data = MOTIONQ_TEST_DATA_DIR;
  const std::filesystem::path dir =
      std::filesystem::path(flags.db_dir) / ("motionq-server-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);

  // The server's own per-RPC log lines go to `server_log` (upload server time is read there).
  std::ostringstream server_log;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(server_log);
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("bench", sink));
  spdlog::set_level(spdlog::level::warn);

  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.engine.db_path = (dir / "motionq.db").string();
  options.engine.default_codebook_path = DefaultCodebookPath();
  options.engine.retain_raw_amc = flags.retain_raw;
  auto server = MotionqServer::Start(options);
  Check(server.status(), "Start");
  const std::string asf = ReadFileOrExit(data + "/07.asf");
  const std::string cmu_dir = std::filesystem::is_directory(flags.cmu_dir) ? flags.cmu_dir : data;
  auto sources = tools::LoadSourceFeatures(cmu_dir, flags.fallback_skeleton,
                                           (*server)->engine().codebook()->codebook.features());
  Check(sources.status(), "LoadSourceFeatures");
  std::printf("stored clips made from %zu real clips in %s\n", sources->size(), cmu_dir.c_str());
  Populate((*server)->engine(), flags.clips, asf, *std::move(sources));
  std::vector<ServerProcessStart> starts;
  for (int run = 0; run < 3; ++run) starts.push_back(StartServerProcess(options.engine.db_path));
  std::sort(starts.begin(), starts.end(),
            [](const auto& a, const auto& b) { return a.ready_ms < b.ready_ms; });
  std::printf(
      "motionq-server start on this database: serving after %.0f ms (median of 3; %.0f-%.0f), "
      "then VmRSS %.1f MB, VmHWM %.1f MB\n",
      starts[1].ready_ms, starts[0].ready_ms, starts[2].ready_ms, starts[1].rss_mb,
      starts[1].hwm_mb);

  auto channel = grpc::CreateChannel((*server)->address(), grpc::InsecureChannelCredentials());
  auto health = grpc::health::v1::Health::NewStub(channel);
  auto query = v1::QueryService::NewStub(channel);
  auto ingest = v1::IngestService::NewStub(channel);
  const std::int64_t clip_count = static_cast<std::int64_t>((*server)->engine().index().size());

  const Call echo = EchoCall(*health);
  const auto search = [&](v1::Rerank rerank, int candidates = 0) {
    return SearchCall(*query, clip_count, rerank, candidates);
  };
  const std::vector<std::pair<std::string, Call>> calls = {
      {"echo (health Check)", echo},
      {"SearchById, histogram only (RERANK_NONE)", search(v1::RERANK_NONE)},
      {"SearchById, approximate (16 candidates by DTW)",
       search(v1::RERANK_UNSPECIFIED, search::kDefaultApproximateCandidates)},
      {"SearchById, exact DTW (default)", search(v1::RERANK_UNSPECIFIED)},
  };
  // Exact searches cost milliseconds: their latency is taken over fewer calls.
  const int exact_calls = std::max(20, flags.latency_calls / 50);

  // The same searches straight on the engine: what the server adds to gRPC's own cost.
  const auto engine_search = [&](search::Rerank rerank, int candidates) -> Call {
    return [&, rerank, candidates](std::mt19937& random) {
      engine::SearchParams params;
      params.options.rerank = rerank;
      params.options.candidates = candidates;
      auto result = (*server)->engine().SearchById(
          std::uniform_int_distribution<std::int64_t>(1, clip_count)(random), params);
      return result.ok() && result->hits.size() == 10;
    };
  };
  std::printf("\n%d clips indexed; top_k 10, chi-square\n", static_cast<int>(clip_count));
  std::printf("%-52s %9s %9s\n", "in-process MotionEngine::SearchById (no gRPC)", "p50 us",
              "p99 us");
  const int rounds = std::max(1, static_cast<int>(flags.seconds + 0.5));
  std::vector<Latency> in_process = MeasureLatencies(
      {engine_search(search::Rerank::kNone, 0),
       engine_search(search::Rerank::kDtwFeatures, search::kDefaultApproximateCandidates)},
      flags.latency_calls, rounds);
  in_process.push_back(
      MeasureLatencies({engine_search(search::Rerank::kDtwFeatures, 0)}, exact_calls, rounds)[0]);
  const char* in_process_names[] = {"histogram only", "approximate (16 candidates)",
                                    "exact DTW (default)"};
  for (std::size_t kind = 0; kind < in_process.size(); ++kind) {
    std::printf("  %-50s %9.0f %9.0f\n", in_process_names[kind], in_process[kind].p50_us,
                in_process[kind].p99_us);
  }

  // Throughput: kinds take turns in rounds of about a second; the median round is reported.
  std::vector<Call> kinds;
  for (const auto& [name, call] : calls) kinds.push_back(call);
  std::vector<Latency> latencies = MeasureLatencies(
      std::vector<Call>(kinds.begin(), kinds.end() - 1), flags.latency_calls, rounds);
  latencies.push_back(MeasureLatencies({kinds.back()}, exact_calls, rounds)[0]);
  std::vector<std::vector<double>> four(calls.size()), eight(calls.size()), cpu(calls.size());
  for (int round = 0; round < rounds; ++round) {
    for (std::size_t kind = 0; kind < calls.size(); ++kind) {
      four[kind].push_back(
          MeasureThroughput(kinds[kind], 4, flags.seconds / rounds).calls_per_second);
      const Throughput at_eight = MeasureThroughput(kinds[kind], 8, flags.seconds / rounds);
      eight[kind].push_back(at_eight.calls_per_second);
      cpu[kind].push_back(at_eight.cpu_us_per_call);
    }
  }
  std::printf(
      "\nover gRPC, loopback (latency in %d blocks per kind; throughput: median of %d rounds)\n",
      rounds, rounds);
  std::printf("%-52s %9s %9s %12s %12s %12s\n", "call", "p50 us", "p99 us", "4 thr /s", "8 thr /s",
              "cpu us/call");
  for (std::size_t kind = 0; kind < calls.size(); ++kind) {
    const double four_median = Median(four[kind]), eight_median = Median(eight[kind]);
    std::printf("%-52s %9.0f %9.0f %12.0f %12.0f %12.0f", calls[kind].first.c_str(),
                latencies[kind].p50_us, latencies[kind].p99_us, four_median, eight_median,
                Median(cpu[kind]));
    if (kind > 0) {
      std::printf("   (p50 echo + %.0f us; %.0f%% / %.0f%% of echo)",
                  latencies[kind].p50_us - latencies[0].p50_us, 100 * four_median / Median(four[0]),
                  100 * eight_median / Median(eight[0]));
    }
    std::printf("\n");
  }

  // Segment search: 3 s of a random stored clip against the whole database, in process and over
  // gRPC beside echo, the kinds taking turns.
  double stored_seconds = 0;
  const std::vector<SegmentQuery> segment_queries =
      SegmentQueries((*server)->engine().index(), clip_count, &stored_seconds);
  if (!segment_queries.empty()) {
    const Call engine_find = [&](std::mt19937& random) {
      const SegmentQuery& chosen = segment_queries[std::uniform_int_distribution<std::size_t>(
          0, segment_queries.size() - 1)(random)];
      search::SegmentSearchOptions options;
      options.k = 10;
      auto result = (*server)->engine().FindSegments(
          chosen.clip_id, {chosen.from_seconds, chosen.from_seconds + kSegmentQuerySeconds},
          options);
      return result.ok() && !result->matches.empty();
    };
    const int segment_calls = std::max(20, flags.latency_calls / 20);
    const std::vector<Latency> segment = MeasureLatencies(
        {echo, engine_find, FindSegmentsCall(*query, segment_queries)}, segment_calls, rounds);
    std::printf(
        "\nsegment search, %.1f h stored, query %.0f s of a stored clip, top 10 (%d calls "
        "each)\n",
        stored_seconds / 3600, kSegmentQuerySeconds, segment_calls);
    std::printf("%-52s %9s %9s\n", "call", "p50 us", "p99 us");
    const char* segment_names[] = {"echo (health Check)", "in-process MotionEngine::FindSegments",
                                   "FindSegments over gRPC"};
    for (std::size_t kind = 0; kind < segment.size(); ++kind) {
      std::printf("%-52s %9.0f %9.0f", segment_names[kind], segment[kind].p50_us,
                  segment[kind].p99_us);
      if (kind == 2) std::printf("   (p50 echo + %.0f us)", segment[2].p50_us - segment[0].p50_us);
      std::printf("\n");
    }
  }

  // Upload: server time from the server's log line for each call.
  const std::string big = LoopedClip(ReadFileOrExit(data + "/07_01.amc"), 10000);
  spdlog::set_level(spdlog::level::info);
  std::vector<double> server_ms;
  std::vector<double> client_ms;
  constexpr std::string_view kLogged = "UploadClip code=OK latency_us=";
  for (int i = 0; i < 5; ++i) {
    server_log.str("");
    const auto start = Clock::now();
    const v1::UploadClipResponse response =
        UploadOrExit(*ingest, "looped_" + std::to_string(i), asf, big);
    client_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    if (response.frame_count() != 10000) {
      std::fprintf(stderr, "upload read %u frames, expected 10000\n", response.frame_count());
      return 1;
    }
    const std::string log = server_log.str();
    if (const std::size_t at = log.find(kLogged); at != std::string::npos) {
      server_ms.push_back(std::atof(log.c_str() + at + kLogged.size()) / 1000);
    }
  }
  spdlog::set_level(spdlog::level::warn);
  std::sort(server_ms.begin(), server_ms.end());
  std::sort(client_ms.begin(), client_ms.end());
  std::printf("\nUploadClip, 10,000 frames (%.1f MB of AMC, 1 MiB chunks, raw AMC %s):\n",
              big.size() / 1e6, flags.retain_raw ? "retained" : "not retained");
  if (!server_ms.empty()) {
    std::printf("  server time median %.1f ms (min %.1f, max %.1f)\n",
                server_ms[server_ms.size() / 2], server_ms.front(), server_ms.back());
  }
  std::printf("  client round trip median %.1f ms\n", client_ms[client_ms.size() / 2]);

  std::printf(
      "\nmemory with %lld clips: VmRSS %.1f MB, VmHWM %.1f MB (server + clients, one "
      "process)\n",
      static_cast<long long>((*server)->engine().index().size()), ProcStatusKb("VmRSS:") / 1024.0,
      ProcStatusKb("VmHWM:") / 1024.0);

  // Operations: metrics on vs off, backup while serving, export.
  ServerOptions with_metrics = options;
  with_metrics.metrics_listen = "127.0.0.1:0";
  auto metered = MotionqServer::Start(with_metrics);
  Check(metered.status(), "Start with metrics");
  auto metered_channel =
      grpc::CreateChannel((*metered)->address(), grpc::InsecureChannelCredentials());
  auto metered_health = grpc::health::v1::Health::NewStub(metered_channel);
  auto metered_query = v1::QueryService::NewStub(metered_channel);
  MeasureMetricsCost(
      {{"echo (health Check)", {echo, EchoCall(*metered_health)}},
       {"SearchById, histogram only",
        {search(v1::RERANK_NONE), SearchCall(*metered_query, clip_count, v1::RERANK_NONE)}}},
      /*blocks=*/std::max(20, flags.latency_calls / 50), /*calls_per_block=*/100,
      /*rounds=*/std::max(10, 4 * rounds), /*seconds_per_round=*/0.25);
  (*metered)->Shutdown(std::chrono::seconds(1));
  (*metered)->Wait();
  metered->reset();

  auto admin = v1::AdminService::NewStub(channel);
  MeasureBackupWhileServing(*admin, search(v1::RERANK_UNSPECIFIED), dir / "backup.db",
                            clip_count + 5);
  const std::string export_clip = LoopedClip(ReadFileOrExit(data + "/07_01.amc"), 40000);
  const v1::UploadClipResponse exported = UploadOrExit(*ingest, "export_40k", asf, export_clip);
  client::Client client(channel);
  MeasureExport(*ingest, client, exported.clip_id(), export_clip.size(), dir / "export.amc", 10);

  (*server)->Shutdown(std::chrono::seconds(1));
  (*server)->Wait();
  server->reset();
  std::filesystem::remove_all(dir);
  return 0;
}

}  // namespace
}  // namespace motionq::server

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  return motionq::server::Run(motionq::server::ParseFlags(argc, argv));
}
