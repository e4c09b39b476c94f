#include "server/guarded_services.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "server/call_policy.h"

namespace motionq::server {
namespace {

// Runs `call` only when the caller's token grants the role `method` needs (server/call_policy.h)
// and, for a clip stream, there is room for one more.
template <typename Call>
grpc::Status Guarded(grpc::ServerContextBase* context, const CallGuards& guards,
                     std::string_view method, Call call) {
  const CallPolicy* policy = FindCallPolicy(method);
  if (policy == nullptr) {
    return {grpc::StatusCode::INTERNAL, absl::StrCat("no call policy for ", std::string(method))};
  }
  if (guards.tokens != nullptr) {
    grpc::Status status = Authorize(*context, *guards.tokens, policy->role);
    if (!status.ok()) return status;
  }
  if (policy->clip_stream && guards.uploads != nullptr) {
    // The call's own deadline, as time left, bounds the wait too.
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        context->deadline() - std::chrono::system_clock::now());
    const std::optional<UploadAdmission::Ticket> ticket = guards.uploads->Admit(
        std::chrono::steady_clock::now() + std::min(guards.upload_wait, left));
    if (!ticket) {
      return {grpc::StatusCode::RESOURCE_EXHAUSTED,
              absl::StrCat("too many uploads in progress (at most ", guards.uploads->limit(),
                           " at once); retry later")};
    }
    spdlog::debug("clip stream admitted ({} of {} places taken)", guards.uploads->in_flight(),
                  guards.uploads->limit());
    return call();  // the ticket is held until the implementation returns
  }
  return call();
}

}  // namespace

grpc::Status GuardedIngestService::RegisterSkeleton(grpc::ServerContext* context,
                                                    const v1::RegisterSkeletonRequest* request,
                                                    v1::RegisterSkeletonResponse* response) {
  return Guarded(context, guards_, "/motionq.v1.IngestService/RegisterSkeleton",
                 [&] { return inner_.RegisterSkeleton(context, request, response); });
}

grpc::Status GuardedIngestService::UploadClip(grpc::ServerContext* context,
                                              grpc::ServerReader<v1::UploadClipRequest>* stream,
                                              v1::UploadClipResponse* response) {
  return Guarded(context, guards_, "/motionq.v1.IngestService/UploadClip",
                 [&] { return inner_.UploadClip(context, stream, response); });
}

grpc::Status GuardedIngestService::GetClip(grpc::ServerContext* context,
                                           const v1::GetClipRequest* request,
                                           v1::GetClipResponse* response) {
  return Guarded(context, guards_, "/motionq.v1.IngestService/GetClip",
                 [&] { return inner_.GetClip(context, request, response); });
}

grpc::Status GuardedIngestService::ListClips(grpc::ServerContext* context,
                                             const v1::ListClipsRequest* request,
                                             v1::ListClipsResponse* response) {
  return Guarded(context, guards_, "/motionq.v1.IngestService/ListClips",
                 [&] { return inner_.ListClips(context, request, response); });
}

grpc::Status GuardedIngestService::DeleteClip(grpc::ServerContext* context,
                                              const v1::DeleteClipRequest* request,
                                              v1::DeleteClipResponse* response) {
  return Guarded(context, guards_, "/motionq.v1.IngestService/DeleteClip",
                 [&] { return inner_.DeleteClip(context, request, response); });
}

grpc::Status GuardedIngestService::ExportClip(grpc::ServerContext* context,
                                              const v1::ExportClipRequest* request,
                                              grpc::ServerWriter<v1::ExportClipResponse>* writer) {
  return Guarded(context, guards_, "/motionq.v1.IngestService/ExportClip",
                 [&] { return inner_.ExportClip(context, request, writer); });
}

grpc::Status GuardedIngestService::GetSkeleton(grpc::ServerContext* context,
                                               const v1::GetSkeletonRequest* request,
                                               v1::GetSkeletonResponse* response) {
  return Guarded(context, guards_, "/motionq.v1.IngestService/GetSkeleton",
                 [&] { return inner_.GetSkeleton(context, request, response); });
}

grpc::Status GuardedIngestService::GetPoses(grpc::ServerContext* context,
                                            const v1::GetPosesRequest* request,
                                            v1::StickFigures* response) {
  return Guarded(context, guards_, "/motionq.v1.IngestService/GetPoses",
                 [&] { return inner_.GetPoses(context, request, response); });
}

grpc::ServerUnaryReactor* GuardedQueryService::SearchById(grpc::CallbackServerContext* context,
                                                          const v1::SearchByIdRequest* request,
                                                          v1::SearchResponse* response) {
  // The checks alone: on the callback path the implementation finishes the call itself.
  grpc::Status admitted = Guarded(context, guards_, "/motionq.v1.QueryService/SearchById",
                                  [] { return grpc::Status::OK; });
  if (admitted.ok()) return inner_.SearchById(context, request, response);
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(std::move(admitted));
  return reactor;
}

grpc::Status GuardedQueryService::SearchByExample(
    grpc::ServerContext* context, grpc::ServerReader<v1::SearchByExampleRequest>* stream,
    v1::SearchResponse* response) {
  return Guarded(context, guards_, "/motionq.v1.QueryService/SearchByExample",
                 [&] { return inner_.SearchByExample(context, stream, response); });
}

grpc::Status GuardedQueryService::FindSegments(grpc::ServerContext* context,
                                               const v1::FindSegmentsRequest* request,
                                               v1::FindSegmentsResponse* response) {
  return Guarded(context, guards_, "/motionq.v1.QueryService/FindSegments",
                 [&] { return inner_.FindSegments(context, request, response); });
}

grpc::Status GuardedQueryService::FindSegmentsByExample(
    grpc::ServerContext* context, grpc::ServerReader<v1::FindSegmentsByExampleRequest>* stream,
    v1::FindSegmentsResponse* response) {
  return Guarded(context, guards_, "/motionq.v1.QueryService/FindSegmentsByExample",
                 [&] { return inner_.FindSegmentsByExample(context, stream, response); });
}

grpc::Status GuardedAdminService::TrainCodebook(grpc::ServerContext* context,
                                                const v1::TrainCodebookRequest* request,
                                                v1::TrainCodebookResponse* response) {
  return Guarded(context, guards_, "/motionq.v1.AdminService/TrainCodebook",
                 [&] { return inner_.TrainCodebook(context, request, response); });
}

grpc::Status GuardedAdminService::GetStats(grpc::ServerContext* context,
                                           const v1::GetStatsRequest* request,
                                           v1::GetStatsResponse* response) {
  return Guarded(context, guards_, "/motionq.v1.AdminService/GetStats",
                 [&] { return inner_.GetStats(context, request, response); });
}

grpc::Status GuardedAdminService::Backup(grpc::ServerContext* context,
                                         const v1::BackupRequest* request,
                                         grpc::ServerWriter<v1::BackupResponse>* writer) {
  return Guarded(context, guards_, "/motionq.v1.AdminService/Backup",
                 [&] { return inner_.Backup(context, request, writer); });
}

void GuardedServices::RegisterWith(grpc::ServerBuilder& builder) {
  builder.RegisterService(&ingest_);
  builder.RegisterService(&query_);
  builder.RegisterService(&admin_);
}

}  // namespace motionq::server
