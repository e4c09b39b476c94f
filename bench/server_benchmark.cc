// motionq-server over loopback, every figure beside a trivial echo RPC measured in the same run
// (the grpc.health.v1 Check call: no work, no storage, same server, same interceptor).
//
//   build-*/bin/server_benchmark [--clips 100000] [--seconds 3] [--latency-calls 5000]
//                                [--db-dir /dev/shm] [--retain-raw on|off]
//
// Set-up (untimed): a MotionqServer in this process over a fresh database in --db-dir (tmpfs
// by default, so the 100,000 one-transaction-each PutClip calls of the set-up do not wait on
// fsync), filled through storage::MotionStore with synthetic clips (random per-window features
// and quantizations under the real default codebook), then the server's index is reloaded.
//
// Measured:
//   engine      MotionEngine::SearchById called in-process (no gRPC): p50 / p99, both modes.
//   latency     one client thread, sequential calls: p50 / p99 of echo, SearchById with
//               histogram ranking only (RERANK_NONE) and SearchById with the default DTW
//               re-ranking of the histogram candidates; random query ids. Measured in blocks
//               of calls, the kinds taking turns (one block per kind per round).
//   throughput  4 and 8 client threads, calls per second of the same three, in rounds of about
//               a second (--seconds rounds, kinds taking turns); the median round. Beside it the
//               process CPU time per call at 8 threads (server and clients together): steadier
//               than calls per second on a VM whose idle and stolen time vary between runs.
//   upload      UploadClip of a 10,000-frame clip (07_01.amc's frames looped and renumbered):
//               server time from the server's own per-RPC log line, and client round trip;
//               median of 5 uploads.
//   memory      VmRSS and VmHWM of this process (server, index, clients) with every clip loaded.
#include <grpcpp/client_context.h>
#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/asf_reader.h"
#include "core/quantization.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "motionq/v1/ingest.grpc.pb.h"
#include "motionq/v1/query.grpc.pb.h"
#include "server/process_tuning.h"
#include "server/server.h"
#include "server/server_config.h"
#include "util/command_line.h"
#include "util/file.h"

namespace motionq::server {
namespace {

using Clock = std::chrono::steady_clock;

struct Flags {
  int clips = 100000;
  double seconds = 3;
  int latency_calls = 5000;
  std::string db_dir = "/dev/shm";
  bool retain_raw = true;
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

// Random clips of 10..40 windows whose features the codebook quantizes, as uploads would be.
void Populate(engine::MotionEngine& engine, int clips, const std::string& asf) {
  auto skeleton = ParseAsf(asf);
  Check(skeleton.status(), "ParseAsf");
  auto skeleton_id = engine.store().PutSkeleton({"bench", asf, engine::ChannelLayoutOf(*skeleton)});
  Check(skeleton_id.status(), "PutSkeleton");
  const auto codebook = engine.codebook();
  const FeatureConfig& config = codebook->codebook.features();
  std::mt19937 random(11);
  std::uniform_int_distribution<int> windows(10, 40);
  std::lognormal_distribution<double> value(0.0, 1.0);
  const char* labels[] = {"walk", "run", "jump", "dance", "climb", "balance", "salsa", "kick"};
  const auto start = Clock::now();
  for (int i = 0; i < clips; ++i) {
    FeatureMatrix features(windows(random), 3);
    for (Eigen::Index r = 0; r < features.rows(); ++r) {
      for (int c = 0; c < 3; ++c) features(r, c) = value(random);
    }
    QuantizedClip quantized = QuantizeFeatures(codebook->codebook, features);
    storage::NewClip clip;
    clip.metadata.name = "synthetic_" + std::to_string(i);
    clip.metadata.label = labels[i % 8];
    clip.metadata.subject = std::to_string(i % 144);
    clip.metadata.fps = 120;
    clip.metadata.frame_count = static_cast<std::int64_t>(features.rows()) * 15 + 45;
    clip.metadata.skeleton_id = skeleton_id->id;
    auto amc = engine.store().EncodeAmc("synthetic clip " + std::to_string(i));
    Check(amc.status(), "EncodeAmc");
    clip.amc = *std::move(amc);
    clip.features = std::move(features);
    clip.window_seconds = config.window_seconds;
    clip.stride_seconds = config.stride_seconds;
    clip.quantization =
        storage::Quantization{codebook->version, quantized.runs, quantized.histogram};
    Check(engine.store().PutClip(clip).status(), "PutClip");
  }
  const auto stored = Clock::now();
  // What a server start on this database does: histograms, metadata and normalised features.
  Check(engine.ReloadIndex(), "ReloadIndex");
  std::printf("set-up: %d synthetic clips stored in %.1f s; index loaded in %.0f ms\n", clips,
              std::chrono::duration<double>(stored - start).count(),
              std::chrono::duration<double, std::milli>(Clock::now() - stored).count());
}

using Call = std::function<bool(std::mt19937&)>;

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

long ProcStatusKb(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field, 0) == 0) return std::atol(line.c_str() + std::strlen(field) + 1);
  }
  return -1;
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
  Populate((*server)->engine(), flags.clips, asf);

  auto channel = grpc::CreateChannel((*server)->address(), grpc::InsecureChannelCredentials());
  auto health = grpc::health::v1::Health::NewStub(channel);
  auto query = v1::QueryService::NewStub(channel);
  auto ingest = v1::IngestService::NewStub(channel);
  const std::int64_t clip_count = static_cast<std::int64_t>((*server)->engine().index().size());

  const Call echo = [&](std::mt19937&) {
    grpc::ClientContext context;
    grpc::health::v1::HealthCheckResponse response;
    return health->Check(&context, grpc::health::v1::HealthCheckRequest(), &response).ok();
  };
  const auto search = [&](v1::Rerank rerank) -> Call {
    return [&, rerank](std::mt19937& random) {
      grpc::ClientContext context;
      v1::SearchByIdRequest request;
      request.set_clip_id(std::uniform_int_distribution<std::int64_t>(1, clip_count)(random));
      request.mutable_options()->set_rerank(rerank);
      v1::SearchResponse response;
      return query->SearchById(&context, request, &response).ok() && response.hits_size() == 10;
    };
  };
  const std::vector<std::pair<std::string, Call>> calls = {
      {"echo (health Check)", echo},
      {"SearchById, histogram only (RERANK_NONE)", search(v1::RERANK_NONE)},
      {"SearchById, default (DTW re-rank of 16 candidates)", search(v1::RERANK_UNSPECIFIED)},
  };

  // The same searches straight on the engine: what the server adds to gRPC's own cost.
  const auto engine_search = [&](Rerank rerank) -> Call {
    return [&, rerank](std::mt19937& random) {
      engine::SearchParams params;
      params.rerank = rerank;
      auto result = (*server)->engine().SearchById(
          std::uniform_int_distribution<std::int64_t>(1, clip_count)(random), params);
      return result.ok() && result->hits.size() == 10;
    };
  };
  std::printf("\n%d clips indexed; top_k 10, chi-square\n", static_cast<int>(clip_count));
  std::printf("%-52s %9s %9s\n", "in-process engine::MotionEngine::SearchById (no gRPC)", "p50 us",
              "p99 us");
  const int rounds = std::max(1, static_cast<int>(flags.seconds + 0.5));
  const std::vector<Latency> in_process =
      MeasureLatencies({engine_search(Rerank::kNone), engine_search(Rerank::kDtwFeatures)},
                       flags.latency_calls, rounds);
  std::printf("  %-50s %9.0f %9.0f\n", "histogram only", in_process[0].p50_us,
              in_process[0].p99_us);
  std::printf("  %-50s %9.0f %9.0f\n", "default (DTW re-rank)", in_process[1].p50_us,
              in_process[1].p99_us);

  // Throughput: kinds take turns in rounds of about a second; the median round is reported.
  std::vector<Call> kinds;
  for (const auto& [name, call] : calls) kinds.push_back(call);
  const std::vector<Latency> latencies = MeasureLatencies(kinds, flags.latency_calls, rounds);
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
  const auto median = [](std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values[values.size() / 2];
  };
  std::printf(
      "\nover gRPC, loopback (latency in %d blocks per kind; throughput: median of %d rounds)\n",
      rounds, rounds);
  std::printf("%-52s %9s %9s %12s %12s %12s\n", "call", "p50 us", "p99 us", "4 thr /s", "8 thr /s",
              "cpu us/call");
  for (std::size_t kind = 0; kind < calls.size(); ++kind) {
    const double four_median = median(four[kind]), eight_median = median(eight[kind]);
    std::printf("%-52s %9.0f %9.0f %12.0f %12.0f %12.0f", calls[kind].first.c_str(),
                latencies[kind].p50_us, latencies[kind].p99_us, four_median, eight_median,
                median(cpu[kind]));
    if (kind > 0) {
      std::printf("   (p50 echo + %.0f us; %.0f%% / %.0f%% of echo)",
                  latencies[kind].p50_us - latencies[0].p50_us, 100 * four_median / median(four[0]),
                  100 * eight_median / median(eight[0]));
    }
    std::printf("\n");
  }

  // Upload: server time from the server's log line for each call.
  const std::string big = LoopedClip(ReadFileOrExit(data + "/07_01.amc"), 10000);
  spdlog::set_level(spdlog::level::info);
  std::vector<double> server_ms;
  std::vector<double> client_ms;
  const std::regex logged("UploadClip code=OK latency_us=([0-9]+)");
  for (int i = 0; i < 5; ++i) {
    server_log.str("");
    grpc::ClientContext context;
    v1::UploadClipResponse response;
    const auto start = Clock::now();
    auto writer = ingest->UploadClip(&context, &response);
    v1::UploadClipRequest request;
    request.mutable_metadata()->set_name("looped_" + std::to_string(i));
    request.mutable_metadata()->set_asf_text(asf);
    writer->Write(request);
    constexpr std::size_t kChunk = 1 << 20;
    for (std::size_t at = 0; at < big.size(); at += kChunk) {
      request.set_amc_chunk(big.substr(at, kChunk));
      writer->Write(request);
    }
    writer->WritesDone();
    const grpc::Status status = writer->Finish();
    client_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    if (!status.ok() || response.frame_count() != 10000) {
      std::fprintf(stderr, "upload failed: %s\n", status.error_message().c_str());
      return 1;
    }
    std::smatch match;
    const std::string log = server_log.str();
    if (std::regex_search(log, match, logged)) server_ms.push_back(std::stod(match[1]) / 1000);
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
