#include "server/admin_service.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "server/grpc_status.h"
#include "server/internal/chunk_writer.h"
#include "server/proto_convert.h"

namespace motionq::server {

grpc::Status AdminServiceImpl::TrainCodebook(grpc::ServerContext* context,
                                             const v1::TrainCodebookRequest* request,
                                             v1::TrainCodebookResponse* response) {
  constexpr std::uint32_t kMaxCount = 10000;
  if (request->restarts() > kMaxCount || request->max_iterations() > kMaxCount) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "restarts and max_iterations must be at most 10000");
  }
  engine::TrainParams params;
  params.filter = StorageFilterFromProto(request->filter());
  params.seed = request->seed();
  params.restarts = static_cast<int>(request->restarts());
  params.max_iterations = static_cast<int>(request->max_iterations());
  auto result = engine_.TrainCodebook(params);
  if (!result.ok()) return ToGrpcStatus(result.status());
  response->set_codebook_version(result->codebook_version);
  response->set_training_clip_count(static_cast<std::uint32_t>(result->training_clip_count));
  response->set_training_window_count(static_cast<std::uint64_t>(result->training_window_count));
  response->set_requantized_clip_count(static_cast<std::uint32_t>(result->requantized_clip_count));
  response->set_log_likelihood(result->log_likelihood);
  return grpc::Status::OK;
}

grpc::Status AdminServiceImpl::GetStats(grpc::ServerContext* context,
                                        const v1::GetStatsRequest* request,
                                        v1::GetStatsResponse* response) {
  auto stats = engine_.GetStats();
  if (!stats.ok()) return ToGrpcStatus(stats.status());
  response->set_clip_count(static_cast<std::uint64_t>(stats->store.clip_count));
  response->set_frame_count(static_cast<std::uint64_t>(stats->store.frame_count));
  response->set_skeleton_count(static_cast<std::uint64_t>(stats->store.skeleton_count));
  response->set_active_codebook_version(stats->codebook->version);
  response->set_codebook_count(static_cast<std::uint32_t>(stats->store.codebook_count));
  response->set_database_bytes(static_cast<std::uint64_t>(stats->database_bytes));
  *response->mutable_active_codebook() = stats->codebook->codebook.ToProto();
  return grpc::Status::OK;
}

grpc::Status AdminServiceImpl::Backup(grpc::ServerContext* context,
                                      const v1::BackupRequest* request,
                                      grpc::ServerWriter<v1::BackupResponse>* writer) {
  const auto start = std::chrono::steady_clock::now();
  const auto seconds_since_start = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto snapshot = engine_.Backup([context] { return internal::CallLiveness(context); });
  if (!snapshot.ok()) return ToGrpcStatus(snapshot.status());
  storage::DatabaseSnapshot& copy = **snapshot;
  spdlog::info("backup: copy of {} clips ({} bytes) ready in {:.2f} s", copy.stats().clip_count,
               copy.size_bytes(), seconds_since_start());

  v1::BackupResponse message;
  v1::BackupHeader& header = *message.mutable_header();
  header.set_size_bytes(static_cast<std::uint64_t>(copy.size_bytes()));
  header.set_clip_count(static_cast<std::uint64_t>(copy.stats().clip_count));
  header.set_skeleton_count(static_cast<std::uint64_t>(copy.stats().skeleton_count));
  header.set_active_codebook_version(copy.stats().active_codebook_version);
  header.set_schema_version(static_cast<std::uint32_t>(copy.stats().schema_version));
  if (!writer->Write(message)) return ToGrpcStatus(internal::WriteFailure(context));
  if (absl::Status sent = internal::WriteChunks(
          context, writer, kBackupChunkBytes,
          [&copy](char* out, std::size_t capacity) { return copy.Read(out, capacity); });
      !sent.ok()) {
    return ToGrpcStatus(sent);
  }
  auto sha256 = copy.FinishSha256();
  if (!sha256.ok()) return ToGrpcStatus(sha256.status());
  message.mutable_trailer()->set_sha256(*sha256);
  if (!writer->Write(message)) return ToGrpcStatus(internal::WriteFailure(context));
  spdlog::info("backup: {} bytes sent in {:.2f} s", copy.size_bytes(), seconds_since_start());
  return grpc::Status::OK;
}

}  // namespace motionq::server
