// motionq-load: a bounded load generator for a running motionq-server.
//
// N client threads share a fixed count of requests, mixing UploadClip (real AMC clips under
// fresh names), SearchById (over clips that exist) and SearchByExample; a separate thread asks
// grpc.health.v1 every --health-interval-ms throughout. Every RPC has a deadline, so the run
// ends by itself even if the server dies. At the end it prints throughput, p50/p99/max latency
// per call kind, errors by status code and the health checks' figures.
//
// --acked FILE appends "clip_id<TAB>name<TAB>frames" for every upload the server acknowledged,
// flushed at once, so a crash test can check afterwards that each of them was kept.
//
// Exit status: 0 when the run completed (errors are reported, not fatal: an overloaded server
// is expected to answer RESOURCE_EXHAUSTED), 2 for bad flags, 1 when setup (registering the
// skeleton) fails.
#include <absl/status/status.h>
#include <grpcpp/channel.h>
#include <grpcpp/client_context.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"
#include "bench/measurements.h"
#include "client/channel.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "motionq/v1/ingest.grpc.pb.h"
#include "motionq/v1/query.grpc.pb.h"
#include "util/command_line.h"
#include "util/file.h"

namespace {

using motionq::bench::Percentile;

using Clock = std::chrono::steady_clock;

struct Flags {
  std::string server = "127.0.0.1:50051";
  int threads = 8;
  int requests = 1000;
  int upload_percent = 20;
  int example_percent = 5;
  std::string asf = MOTIONQ_TEST_DATA_DIR "/07.asf";
  std::vector<std::string> amc;
  std::string token;
  std::string ca_file;
  std::string cert_file;
  std::string key_file;
  std::string acked;
  std::string name_prefix;
  int deadline_ms = 30000;
  int health_interval_ms = 100;
  std::size_t chunk_bytes = 64 * 1024;
};

// Fills `flags` from the command line; false (after saying why) on a bad combination. A bad
// flag exits 2 after saying why, --help exits 0 after printing the flags.
bool ParseFlags(int argc, char** argv, Flags* flags) {
  motionq::CommandLine line(
      "motionq-load [options]",
      "A bounded load generator for a running motionq-server: N client threads share a fixed "
      "count of requests (UploadClip, SearchById, SearchByExample) while a separate thread asks "
      "the health service; prints throughput, latency per call kind, errors by status code and "
      "the health checks' figures.");
  CLI::App& app = line.app();
  motionq::AddText(app, "--server", &flags->server, "HOST:PORT", "server address");
  motionq::AddInteger(app, "--threads", &flags->threads, 1, 1000, "N", "client threads");
  motionq::AddInteger(app, "--requests", &flags->requests, 1, 100000000, "N",
                      "total requests over all threads");
  motionq::AddInteger(app, "--upload-percent", &flags->upload_percent, 0, 100, "P",
                      "share of UploadClip calls");
  motionq::AddInteger(app, "--example-percent", &flags->example_percent, 0, 100, "P",
                      "share of SearchByExample calls; the rest is SearchById");
  motionq::AddText(app, "--asf", &flags->asf, "PATH", "skeleton for the clips");
  motionq::AddTexts(app, "--amc", &flags->amc, "PATH",
                    "clip to upload and search with (default: the CMU clips in tests/data)");
  motionq::AddText(app, "--token", &flags->token, "TOKEN",
                   "sent as \"authorization: Bearer TOKEN\" (needs write)");
  motionq::AddText(app, "--ca-file", &flags->ca_file, "PEM", "use TLS, trusting this CA");
  motionq::AddText(app, "--cert", &flags->cert_file, "PEM", "client certificate for mutual TLS");
  motionq::AddText(app, "--key", &flags->key_file, "PEM", "its private key");
  motionq::AddText(app, "--acked", &flags->acked, "FILE",
                   "append \"id<TAB>name<TAB>frames\" per acknowledged upload");
  motionq::AddText(app, "--name-prefix", &flags->name_prefix, "TEXT",
                   "clip names are PREFIX-THREAD-N (default: load-PID)");
  motionq::AddInteger(app, "--deadline-ms", &flags->deadline_ms, 1, 86400000, "N",
                      "deadline of every call");
  motionq::AddInteger(app, "--health-interval-ms", &flags->health_interval_ms, 1, 3600000, "N",
                      "pause between health checks");
  if (std::optional<int> exit_status = line.ParseMain(argc, argv)) std::exit(*exit_status);
  if (flags->upload_percent + flags->example_percent > 100) {
    std::fprintf(stderr, "motionq-load: --upload-percent + --example-percent exceeds 100\n");
    return false;
  }
  if (flags->amc.empty()) {
    for (const char* name : {"07_01.amc", "09_01.amc", "16_35.amc", "141_01.amc"}) {
      flags->amc.push_back(std::string(MOTIONQ_TEST_DATA_DIR) + "/" + name);
    }
  }
  if (flags->name_prefix.empty()) flags->name_prefix = "load-" + std::to_string(getpid());
  return true;
}

struct Clip {
  std::string name;  // file name, for messages
  std::string amc;
};

// Latencies and status codes of one kind of call, merged over the threads at the end.
struct CallStats {
  std::vector<double> latency_ms;  // successful calls only
  std::map<grpc::StatusCode, int> errors;

  void Add(const grpc::Status& status, Clock::duration elapsed) {
    if (status.ok()) {
      latency_ms.push_back(std::chrono::duration<double, std::milli>(elapsed).count());
    } else {
      ++errors[status.error_code()];
    }
  }
  void Merge(const CallStats& other) {
    latency_ms.insert(latency_ms.end(), other.latency_ms.begin(), other.latency_ms.end());
    for (const auto& [code, count] : other.errors) errors[code] += count;
  }
  int calls() const {
    int total = static_cast<int>(latency_ms.size());
    for (const auto& [code, count] : errors) total += count;
    return total;
  }
};

std::string CodeName(grpc::StatusCode code) {
  return absl::StatusCodeToString(static_cast<absl::StatusCode>(code));
}

void PrintStats(const char* kind, const CallStats& stats) {
  std::printf("%-16s calls %6d  ok %6zu  p50 %8.2f ms  p99 %8.2f ms  max %8.2f ms", kind,
              stats.calls(), stats.latency_ms.size(), Percentile(stats.latency_ms, 0.50),
              Percentile(stats.latency_ms, 0.99), Percentile(stats.latency_ms, 1.0));
  for (const auto& [code, count] : stats.errors)
    std::printf("  %s %d", CodeName(code).c_str(), count);
  std::printf("\n");
}

class LoadRun {
 public:
  LoadRun(const Flags& flags, std::shared_ptr<grpc::Channel> channel, std::vector<Clip> clips)
      : flags_(flags),
        channel_(std::move(channel)),
        clips_(std::move(clips)),
        ingest_(motionq::v1::IngestService::NewStub(channel_)),
        query_(motionq::v1::QueryService::NewStub(channel_)) {}

  bool Setup(std::string* error) {
    absl::StatusOr<std::string> asf = motionq::ReadFile(flags_.asf);
    if (!asf.ok()) {
      *error = std::string(asf.status().message());
      return false;
    }
    motionq::v1::RegisterSkeletonRequest request;
    request.set_asf_text(*asf);
    motionq::v1::RegisterSkeletonResponse response;
    grpc::ClientContext context;
    Prepare(&context);
    const grpc::Status status = ingest_->RegisterSkeleton(&context, request, &response);
    if (!status.ok()) {
      *error = std::string("RegisterSkeleton: ") + CodeName(status.error_code()) + ": " +
               status.error_message();
      return false;
    }
    skeleton_id_ = response.skeleton_id();

    motionq::v1::ListClipsRequest list;
    list.set_page_size(1000);
    motionq::v1::ListClipsResponse page;
    grpc::ClientContext list_context;
    Prepare(&list_context);
    if (ingest_->ListClips(&list_context, list, &page).ok()) {
      for (const auto& clip : page.clips()) known_ids_.push_back(clip.clip_id());
    }
    if (!flags_.acked.empty()) {
      acked_ = std::fopen(flags_.acked.c_str(), "a");
      if (acked_ == nullptr) {
        *error = "cannot open " + flags_.acked;
        return false;
      }
    }
    return true;
  }

  void Run() {
    std::atomic<bool> done{false};
    std::thread health([&] { HealthLoop(done); });
    const Clock::time_point start = Clock::now();
    std::vector<std::thread> workers;
    std::vector<CallStats> uploads(flags_.threads), by_id(flags_.threads),
        by_example(flags_.threads);
    for (int t = 0; t < flags_.threads; ++t) {
      workers.emplace_back([&, t] { Worker(t, &uploads[t], &by_id[t], &by_example[t]); });
    }
    for (std::thread& worker : workers) worker.join();
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    done = true;
    health.join();
    if (acked_ != nullptr) std::fclose(acked_);

    CallStats all_uploads, all_by_id, all_by_example, all;
    for (int t = 0; t < flags_.threads; ++t) {
      all_uploads.Merge(uploads[t]);
      all_by_id.Merge(by_id[t]);
      all_by_example.Merge(by_example[t]);
    }
    all.Merge(all_uploads);
    all.Merge(all_by_id);
    all.Merge(all_by_example);
    std::printf("motionq-load: %d requests, %d threads, %.2f s: %.1f requests/s, %d errors\n",
                all.calls(), flags_.threads, seconds, all.calls() / seconds,
                all.calls() - static_cast<int>(all.latency_ms.size()));
    PrintStats("UploadClip", all_uploads);
    PrintStats("SearchById", all_by_id);
    PrintStats("SearchByExample", all_by_example);
    PrintStats("all", all);
    PrintStats("health", health_);
    std::printf("acknowledged uploads: %d\n", acknowledged_.load());
  }

 private:
  enum class Kind { kUpload, kById, kByExample };

  void Prepare(grpc::ClientContext* context) const {
    context->set_deadline(std::chrono::system_clock::now() +
                          std::chrono::milliseconds(flags_.deadline_ms));
  }

  Kind KindOf(int request) const {
    // A fixed interleaving: the same request number always makes the same kind of call.
    const int slot = static_cast<int>((static_cast<std::uint64_t>(request) * 2654435761u) % 100);
    if (slot < flags_.upload_percent) return Kind::kUpload;
    if (slot < flags_.upload_percent + flags_.example_percent) return Kind::kByExample;
    return Kind::kById;
  }

  void Worker(int thread, CallStats* uploads, CallStats* by_id, CallStats* by_example) {
    std::mt19937_64 random(thread + 1);
    for (int n = 0;; ++n) {
      const int request = next_request_++;
      if (request >= flags_.requests) return;
      const Clip& clip = clips_[random() % clips_.size()];
      Kind kind = KindOf(request);
      std::int64_t id = 0;
      if (kind == Kind::kById) {
        std::lock_guard<std::mutex> lock(ids_mutex_);
        if (known_ids_.empty()) {
          kind = Kind::kByExample;  // nothing stored yet to search by
        } else {
          id = known_ids_[random() % known_ids_.size()];
        }
      }
      const Clock::time_point start = Clock::now();
      switch (kind) {
        case Kind::kUpload: {
          const std::string name =
              flags_.name_prefix + "-" + std::to_string(thread) + "-" + std::to_string(n);
          motionq::v1::UploadClipResponse response;
          const grpc::Status status = Upload(clip, name, &response);
          uploads->Add(status, Clock::now() - start);
          if (status.ok()) Acknowledge(response, name);
          break;
        }
        case Kind::kById: {
          motionq::v1::SearchByIdRequest search;
          search.set_clip_id(id);
          search.mutable_options()->set_top_k(5);
          motionq::v1::SearchResponse response;
          grpc::ClientContext context;
          Prepare(&context);
          const grpc::Status status = query_->SearchById(&context, search, &response);
          // Another load run may have deleted the clip: NOT_FOUND is an answer, not a failure.
          by_id->Add(status.error_code() == grpc::StatusCode::NOT_FOUND ? grpc::Status::OK : status,
                     Clock::now() - start);
          break;
        }
        case Kind::kByExample: {
          motionq::v1::SearchResponse response;
          const grpc::Status status = SearchByExample(clip, &response);
          by_example->Add(status, Clock::now() - start);
          break;
        }
      }
    }
  }

  template <typename Request, typename Metadata, typename Writer>
  bool Stream(Writer& writer, const Metadata& metadata, const std::string& amc) const {
    Request request;
    *request.mutable_metadata() = metadata;
    bool open = writer.Write(request);
    for (std::size_t at = 0; open && at < amc.size(); at += flags_.chunk_bytes) {
      request.set_amc_chunk(amc.substr(at, flags_.chunk_bytes));
      open = writer.Write(request);
    }
    return writer.WritesDone();
  }

  grpc::Status Upload(const Clip& clip, const std::string& name,
                      motionq::v1::UploadClipResponse* response) {
    grpc::ClientContext context;
    Prepare(&context);
    auto writer = ingest_->UploadClip(&context, response);
    motionq::v1::ClipMetadata metadata;
    metadata.set_name(name);
    metadata.set_skeleton_id(skeleton_id_);
    metadata.set_fps(120);
    metadata.set_label("load");
    Stream<motionq::v1::UploadClipRequest>(*writer, metadata, clip.amc);
    return writer->Finish();
  }

  grpc::Status SearchByExample(const Clip& clip, motionq::v1::SearchResponse* response) {
    grpc::ClientContext context;
    Prepare(&context);
    auto writer = query_->SearchByExample(&context, response);
    motionq::v1::ExampleMetadata metadata;
    metadata.set_skeleton_id(skeleton_id_);
    metadata.set_fps(120);
    metadata.set_name(clip.name);
    metadata.mutable_options()->set_top_k(5);
    Stream<motionq::v1::SearchByExampleRequest>(*writer, metadata, clip.amc);
    return writer->Finish();
  }

  void Acknowledge(const motionq::v1::UploadClipResponse& response, const std::string& name) {
    ++acknowledged_;
    std::lock_guard<std::mutex> lock(ids_mutex_);
    known_ids_.push_back(response.clip_id());
    if (acked_ != nullptr) {
      std::fprintf(acked_, "%lld\t%s\t%u\n", static_cast<long long>(response.clip_id()),
                   name.c_str(), static_cast<unsigned>(response.frame_count()));
      std::fflush(acked_);
    }
  }

  void HealthLoop(const std::atomic<bool>& done) {
    auto health = grpc::health::v1::Health::NewStub(channel_);
    while (!done) {
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
      grpc::health::v1::HealthCheckResponse response;
      const Clock::time_point start = Clock::now();
      grpc::Status status = health->Check(&context, {}, &response);
      if (status.ok() && response.status() != grpc::health::v1::HealthCheckResponse::SERVING) {
        status = grpc::Status(grpc::StatusCode::UNAVAILABLE, "not serving");
      }
      health_.Add(status, Clock::now() - start);
      std::this_thread::sleep_for(std::chrono::milliseconds(flags_.health_interval_ms));
    }
  }

  const Flags& flags_;
  std::shared_ptr<grpc::Channel> channel_;
  std::vector<Clip> clips_;
  std::unique_ptr<motionq::v1::IngestService::Stub> ingest_;
  std::unique_ptr<motionq::v1::QueryService::Stub> query_;
  std::int64_t skeleton_id_ = 0;
  std::atomic<int> next_request_{0};
  std::atomic<int> acknowledged_{0};
  std::mutex ids_mutex_;
  std::vector<std::int64_t> known_ids_;  // guarded by ids_mutex_
  std::FILE* acked_ = nullptr;           // guarded by ids_mutex_
  CallStats health_;                     // health thread only
};

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  if (!ParseFlags(argc, argv, &flags)) return 2;
  std::vector<Clip> clips;
  for (const std::string& path : flags.amc) {
    absl::StatusOr<std::string> amc = motionq::ReadFile(path);
    if (!amc.ok()) {
      std::fprintf(stderr, "motionq-load: %s\n", std::string(amc.status().message()).c_str());
      return 2;
    }
    clips.push_back({path.substr(path.find_last_of('/') + 1), *std::move(amc)});
  }

  motionq::client::ChannelOptions channel_options;
  channel_options.target = flags.server;
  channel_options.security = {flags.token, flags.ca_file, flags.cert_file, flags.key_file};
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel =
      motionq::client::CreateChannel(channel_options);
  if (!channel.ok()) {
    std::fprintf(stderr, "motionq-load: %s\n", channel.status().ToString().c_str());
    return 2;
  }

  LoadRun run(flags, *std::move(channel), std::move(clips));
  std::string error;
  if (!run.Setup(&error)) {
    std::fprintf(stderr, "motionq-load: %s\n", error.c_str());
    return 1;
  }
  run.Run();
  return 0;
}
