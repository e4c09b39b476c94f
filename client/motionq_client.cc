#include "client/motionq_client.h"

#include <grpcpp/client_context.h>
#include <grpcpp/support/sync_stream.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <memory>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "client/download_file.h"

namespace motionq::client {
namespace {

absl::Status ToAbslStatus(const grpc::Status& status) {
  // The two code enums share their numeric values by design.
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
}

// Runs `attempt(context)` under one deadline shared by every attempt; when `retryable`, repeats
// it with exponential backoff while it fails UNAVAILABLE and the deadline leaves room.
template <typename Attempt>
absl::Status CallWithRetries(const ClientOptions& options, bool retryable, Attempt attempt) {
  const absl::Time deadline = absl::Now() + options.deadline;
  const int max_attempts = retryable ? std::max(1, options.max_attempts) : 1;
  absl::Duration backoff = options.initial_backoff;
  for (int attempt_number = 1;; ++attempt_number) {
    grpc::ClientContext context;
    context.set_deadline(absl::ToChronoTime(deadline));
    absl::Status status = attempt(context);
    if (status.ok() || !absl::IsUnavailable(status) || attempt_number >= max_attempts ||
        absl::Now() + backoff >= deadline) {
      return status;
    }
    absl::SleepFor(backoff);
    backoff = std::min(backoff * 2, options.max_backoff);
  }
}

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};

// Client-streaming call whose first message is `first` and whose following messages carry the
// bytes of `path`, `chunk_bytes` at a time. `open(context, response)` starts the call.
template <typename Request, typename Response, typename Open>
absl::Status StreamFile(grpc::ClientContext& context, Open open, const Request& first,
                        const std::string& path, std::size_t chunk_bytes, Response* response) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (file == nullptr) return absl::ErrnoToStatus(errno, absl::StrCat("cannot open ", path));

  std::unique_ptr<grpc::ClientWriter<Request>> writer = open(&context, response);
  bool stream_open = writer->Write(first);
  std::string buffer(std::max<std::size_t>(chunk_bytes, 1), '\0');
  while (stream_open) {
    const std::size_t read = std::fread(buffer.data(), 1, buffer.size(), file.get());
    if (read > 0) {
      Request chunk;
      chunk.set_amc_chunk(buffer.data(), read);
      stream_open = writer->Write(chunk);
    }
    if (read < buffer.size()) break;
  }
  if (std::ferror(file.get()) != 0) {
    const int read_errno = errno;
    context.TryCancel();
    writer->Finish().IgnoreError();
    return absl::ErrnoToStatus(read_errno, absl::StrCat("cannot read ", path));
  }
  // After a failed Write the stream is broken and Finish reports the server's reason.
  if (stream_open) writer->WritesDone();
  return ToAbslStatus(writer->Finish());
}

// Reads a file-shaped server stream (a header, chunks, and for a backup a trailer) into a new
// DownloadFile at `path` and commits it against the announced size and SHA-256.
template <typename Response, typename Header>
absl::Status ReceiveFile(grpc::ClientContext& context,
                         grpc::ClientReaderInterface<Response>& reader, const std::string& path,
                         Header* header) {
  absl::StatusOr<DownloadFile> file = DownloadFile::Create(path);
  if (!file.ok()) {
    context.TryCancel();
    reader.Finish().IgnoreError();
    return file.status();
  }
  absl::Status problem;
  bool have_header = false;
  std::string sha256;
  Response message;
  while (problem.ok() && reader.Read(&message)) {
    if (message.has_header() && !have_header) {
      *header = message.header();
      have_header = true;
    } else if (message.payload_case() == Response::kChunk && have_header) {
      problem = file->Append(message.chunk());
    } else if constexpr (requires { message.trailer(); }) {
      if (message.has_trailer() && have_header) {
        sha256 = message.trailer().sha256();
      } else {
        problem = absl::InternalError("the server's stream is out of order");
      }
    } else {
      problem = absl::InternalError("the server's stream is out of order");
    }
  }
  if (!problem.ok()) context.TryCancel();
  const absl::Status status = ToAbslStatus(reader.Finish());
  if (!problem.ok()) return problem;
  if (!status.ok()) return status;
  if (!have_header) return absl::InternalError("the server sent no header");
  if constexpr (requires { header->sha256(); }) sha256 = header->sha256();
  return file->Commit(header->size_bytes(), sha256);
}

template <typename Response>
absl::StatusOr<Response> ResponseOr(absl::Status status, Response response) {
  if (!status.ok()) return status;
  return response;
}

}  // namespace

Client::Client(std::shared_ptr<grpc::Channel> channel, ClientOptions options)
    : ingest_(v1::IngestService::NewStub(channel)),
      query_(v1::QueryService::NewStub(channel)),
      admin_(v1::AdminService::NewStub(channel)),
      health_(grpc::health::v1::Health::NewStub(channel)),
      options_(options) {}

absl::StatusOr<v1::RegisterSkeletonResponse> Client::RegisterSkeleton(const std::string& asf_text) {
  v1::RegisterSkeletonRequest request;
  request.set_asf_text(asf_text);
  v1::RegisterSkeletonResponse response;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    return ToAbslStatus(ingest_->RegisterSkeleton(&context, request, &response));
  });
  return ResponseOr(std::move(status), std::move(response));
}

absl::StatusOr<v1::UploadClipResponse> Client::UploadClip(const v1::ClipMetadata& metadata,
                                                          const std::string& amc_path) {
  v1::UploadClipRequest first;
  *first.mutable_metadata() = metadata;
  v1::UploadClipResponse response;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    response.Clear();
    auto open = [this](grpc::ClientContext* c, v1::UploadClipResponse* r) {
      return ingest_->UploadClip(c, r);
    };
    return StreamFile(context, open, first, amc_path, options_.chunk_bytes, &response);
  });
  return ResponseOr(std::move(status), std::move(response));
}

absl::StatusOr<v1::GetClipResponse> Client::GetClip(int64_t clip_id) {
  v1::GetClipRequest request;
  request.set_clip_id(clip_id);
  v1::GetClipResponse response;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    return ToAbslStatus(ingest_->GetClip(&context, request, &response));
  });
  return ResponseOr(std::move(status), std::move(response));
}

absl::StatusOr<v1::ListClipsResponse> Client::ListClips(const v1::ListClipsRequest& request) {
  v1::ListClipsResponse response;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    return ToAbslStatus(ingest_->ListClips(&context, request, &response));
  });
  return ResponseOr(std::move(status), std::move(response));
}

absl::Status Client::DeleteClip(int64_t clip_id) {
  v1::DeleteClipRequest request;
  request.set_clip_id(clip_id);
  v1::DeleteClipResponse response;
  // Not retried: a repeat after a lost reply would report NOT_FOUND for a delete that worked.
  return CallWithRetries(options_, /*retryable=*/false, [&](auto& context) {
    return ToAbslStatus(ingest_->DeleteClip(&context, request, &response));
  });
}

absl::StatusOr<v1::SearchResponse> Client::SearchById(const v1::SearchByIdRequest& request) {
  v1::SearchResponse response;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    return ToAbslStatus(query_->SearchById(&context, request, &response));
  });
  return ResponseOr(std::move(status), std::move(response));
}

absl::StatusOr<v1::SearchResponse> Client::SearchByExample(const v1::ExampleMetadata& metadata,
                                                           const std::string& amc_path) {
  v1::SearchByExampleRequest first;
  *first.mutable_metadata() = metadata;
  v1::SearchResponse response;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    response.Clear();
    auto open = [this](grpc::ClientContext* c, v1::SearchResponse* r) {
      return query_->SearchByExample(c, r);
    };
    return StreamFile(context, open, first, amc_path, options_.chunk_bytes, &response);
  });
  return ResponseOr(std::move(status), std::move(response));
}

absl::StatusOr<v1::FindSegmentsResponse> Client::FindSegments(
    const v1::FindSegmentsRequest& request) {
  v1::FindSegmentsResponse response;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    return ToAbslStatus(query_->FindSegments(&context, request, &response));
  });
  return ResponseOr(std::move(status), std::move(response));
}

absl::StatusOr<v1::FindSegmentsResponse> Client::FindSegmentsByExample(
    const v1::SegmentExampleMetadata& metadata, const std::string& amc_path) {
  v1::FindSegmentsByExampleRequest first;
  *first.mutable_metadata() = metadata;
  v1::FindSegmentsResponse response;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    response.Clear();
    auto open = [this](grpc::ClientContext* c, v1::FindSegmentsResponse* r) {
      return query_->FindSegmentsByExample(c, r);
    };
    return StreamFile(context, open, first, amc_path, options_.chunk_bytes, &response);
  });
  return ResponseOr(std::move(status), std::move(response));
}

absl::StatusOr<v1::TrainCodebookResponse> Client::TrainCodebook(
    const v1::TrainCodebookRequest& request) {
  v1::TrainCodebookResponse response;
  // Not retried: each run stores a new codebook version and re-quantizes every clip.
  absl::Status status = CallWithRetries(options_, /*retryable=*/false, [&](auto& context) {
    return ToAbslStatus(admin_->TrainCodebook(&context, request, &response));
  });
  return ResponseOr(std::move(status), std::move(response));
}

absl::StatusOr<v1::GetStatsResponse> Client::GetStats() {
  v1::GetStatsRequest request;
  v1::GetStatsResponse response;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    return ToAbslStatus(admin_->GetStats(&context, request, &response));
  });
  return ResponseOr(std::move(status), std::move(response));
}

absl::StatusOr<v1::ExportedClip> Client::ExportClip(int64_t clip_id, v1::ClipFormat format,
                                                    const std::string& path) {
  v1::ExportClipRequest request;
  request.set_clip_id(clip_id);
  request.set_format(format);
  v1::ExportedClip header;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    auto reader = ingest_->ExportClip(&context, request);
    return ReceiveFile(context, *reader, path, &header);
  });
  return ResponseOr(std::move(status), std::move(header));
}

absl::StatusOr<v1::GetSkeletonResponse> Client::GetSkeleton(int64_t skeleton_id) {
  v1::GetSkeletonRequest request;
  request.set_skeleton_id(skeleton_id);
  v1::GetSkeletonResponse response;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    return ToAbslStatus(ingest_->GetSkeleton(&context, request, &response));
  });
  return ResponseOr(std::move(status), std::move(response));
}

absl::StatusOr<v1::StickFigures> Client::GetPoses(int64_t clip_id, uint32_t count) {
  v1::GetPosesRequest request;
  request.set_clip_id(clip_id);
  request.set_count(count);
  v1::StickFigures response;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    return ToAbslStatus(ingest_->GetPoses(&context, request, &response));
  });
  return ResponseOr(std::move(status), std::move(response));
}

absl::StatusOr<v1::BackupHeader> Client::Backup(const std::string& path) {
  v1::BackupHeader header;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    auto reader = admin_->Backup(&context, v1::BackupRequest());
    return ReceiveFile(context, *reader, path, &header);
  });
  return ResponseOr(std::move(status), std::move(header));
}

absl::StatusOr<grpc::health::v1::HealthCheckResponse::ServingStatus> Client::CheckHealth(
    const std::string& service) {
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  absl::Status status = CallWithRetries(options_, /*retryable=*/true, [&](auto& context) {
    return ToAbslStatus(health_->Check(&context, request, &response));
  });
  if (!status.ok()) return status;
  return response.status();
}

}  // namespace motionq::client
