// A small synchronous client for the motionq gRPC services (ingest, query, admin, health).
//
// Every call runs under one deadline (ClientOptions::deadline) that covers all of its attempts.
// Calls that are safe to repeat -- reads, searches, skeleton registration and uploads, which
// the server makes idempotent by content -- are retried with exponential backoff while the
// server is UNAVAILABLE and the deadline allows; DeleteClip and TrainCodebook are never
// retried. Uploads stream the AMC file in chunks of ClientOptions::chunk_bytes, read from disk
// as they are sent (the file is never held in memory whole) and re-read from the start on a
// retry.
//
// Errors come back as absl::Status with the gRPC code and message unchanged; local file errors
// carry the errno's code (NOT_FOUND for a missing file) and the path. No exceptions.
// Thread-safe: one Client may be used by several threads at once.
#ifndef MOTIONQ_CLIENT_MOTIONQ_CLIENT_H_
#define MOTIONQ_CLIENT_MOTIONQ_CLIENT_H_

#include <grpcpp/channel.h>

#include <cstddef>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "motionq/v1/admin.grpc.pb.h"
#include "motionq/v1/ingest.grpc.pb.h"
#include "motionq/v1/query.grpc.pb.h"

namespace motionq::client {

struct ClientOptions {
  // Time budget of one call including its retries.
  absl::Duration deadline = absl::Seconds(30);
  // Size of the AMC chunks an upload streams; at least 1.
  std::size_t chunk_bytes = 64 * 1024;
  // Attempts of a retryable call (1 = no retry).
  int max_attempts = 4;
  // Wait before the first retry; doubled per retry up to max_backoff.
  absl::Duration initial_backoff = absl::Milliseconds(100);
  absl::Duration max_backoff = absl::Seconds(2);
};

class Client {
 public:
  Client(std::shared_ptr<grpc::Channel> channel, ClientOptions options = {});

  const ClientOptions& options() const { return options_; }

  absl::StatusOr<v1::RegisterSkeletonResponse> RegisterSkeleton(const std::string& asf_text);

  // Streams `metadata`, then the bytes of the file at `amc_path`.
  absl::StatusOr<v1::UploadClipResponse> UploadClip(const v1::ClipMetadata& metadata,
                                                    const std::string& amc_path);

  absl::StatusOr<v1::GetClipResponse> GetClip(int64_t clip_id);
  absl::StatusOr<v1::ListClipsResponse> ListClips(const v1::ListClipsRequest& request);
  absl::Status DeleteClip(int64_t clip_id);

  absl::StatusOr<v1::SearchResponse> SearchById(const v1::SearchByIdRequest& request);
  // Streams `metadata`, then the bytes of the file at `amc_path`; nothing is stored.
  absl::StatusOr<v1::SearchResponse> SearchByExample(const v1::ExampleMetadata& metadata,
                                                     const std::string& amc_path);

  absl::StatusOr<v1::FindSegmentsResponse> FindSegments(const v1::FindSegmentsRequest& request);
  // Streams `metadata`, then the bytes of the file at `amc_path`; nothing is stored.
  absl::StatusOr<v1::FindSegmentsResponse> FindSegmentsByExample(
      const v1::SegmentExampleMetadata& metadata, const std::string& amc_path);

  absl::StatusOr<v1::TrainCodebookResponse> TrainCodebook(const v1::TrainCodebookRequest& request);
  absl::StatusOr<v1::GetStatsResponse> GetStats();

  // Writes stored clip `clip_id` in `format` to the file `path` (client/download_file.h: put in
  // place only once its size and SHA-256 match the server's header; DATA_LOSS otherwise, and
  // the path is left as it was). Returns the header.
  absl::StatusOr<v1::ExportedClip> ExportClip(int64_t clip_id, v1::ClipFormat format,
                                              const std::string& path);
  absl::StatusOr<v1::GetSkeletonResponse> GetSkeleton(int64_t skeleton_id);
  // `count` 0 asks for the server's default (8).
  absl::StatusOr<v1::StickFigures> GetPoses(int64_t clip_id, uint32_t count);
  // Writes a consistent copy of the server's database to the file `path`, verified and put in
  // place the same way. Returns the header (what the copy holds).
  absl::StatusOr<v1::BackupHeader> Backup(const std::string& path);

  // grpc.health.v1.Health/Check for `service` (empty: the whole server).
  absl::StatusOr<grpc::health::v1::HealthCheckResponse::ServingStatus> CheckHealth(
      const std::string& service = "");

 private:
  std::unique_ptr<v1::IngestService::Stub> ingest_;
  std::unique_ptr<v1::QueryService::Stub> query_;
  std::unique_ptr<v1::AdminService::Stub> admin_;
  std::unique_ptr<grpc::health::v1::Health::Stub> health_;
  ClientOptions options_;
};

}  // namespace motionq::client

#endif  // MOTIONQ_CLIENT_MOTIONQ_CLIENT_H_
