// Front ends for the motionq services that check a call before the implementation runs, so a
// refused call never reaches the engine (nothing read, nothing stored):
//
// 1. the caller's token (server/auth.h), when the server has a tokens file, for the role the
//    method needs (server/call_policy.h): UNAUTHENTICATED / PERMISSION_DENIED;
// 2. for the clip streams (UploadClip, SearchByExample, FindSegmentsByExample), a place in the
//    UploadAdmission bound, waited for up to CallGuards::upload_wait: RESOURCE_EXHAUSTED when
//    none came free. The place is held until the implementation returns.
//
// The health and reflection services are not wrapped and stay open.
//
// Each front end exists because a gRPC C++ server interceptor cannot end a call with a status
// of its own before the handler runs; it only forwards, naming its method for the policy.
//
// Thread safety: as the wrapped services. The implementations, the token table and the
// admission must outlive the front ends.
#ifndef MOTIONQ_SERVER_GUARDED_SERVICES_H_
#define MOTIONQ_SERVER_GUARDED_SERVICES_H_

#include <grpcpp/server_builder.h>

#include <chrono>

#include "motionq/v1/admin.grpc.pb.h"
#include "motionq/v1/ingest.grpc.pb.h"
#include "motionq/v1/query.grpc.pb.h"
#include "server/auth.h"
#include "server/internal/arena_message_allocator.h"
#include "server/query_service.h"
#include "server/upload_admission.h"

namespace motionq::server {

struct CallGuards {
  const TokenTable* tokens = nullptr;  // null: no authentication
  UploadAdmission* uploads = nullptr;  // null: no bound on concurrent clip streams
  // How long a clip stream may wait for a place (never past the call's deadline).
  std::chrono::milliseconds upload_wait = kDefaultUploadAdmissionWait;
};

class GuardedIngestService final : public v1::IngestService::Service {
 public:
  GuardedIngestService(v1::IngestService::Service* inner, CallGuards guards)
      : inner_(*inner), guards_(guards) {}

  grpc::Status RegisterSkeleton(grpc::ServerContext* context,
                                const v1::RegisterSkeletonRequest* request,
                                v1::RegisterSkeletonResponse* response) override;
  grpc::Status UploadClip(grpc::ServerContext* context,
                          grpc::ServerReader<v1::UploadClipRequest>* stream,
                          v1::UploadClipResponse* response) override;
  grpc::Status GetClip(grpc::ServerContext* context, const v1::GetClipRequest* request,
                       v1::GetClipResponse* response) override;
  grpc::Status ListClips(grpc::ServerContext* context, const v1::ListClipsRequest* request,
                         v1::ListClipsResponse* response) override;
  grpc::Status DeleteClip(grpc::ServerContext* context, const v1::DeleteClipRequest* request,
                          v1::DeleteClipResponse* response) override;
  grpc::Status ExportClip(grpc::ServerContext* context, const v1::ExportClipRequest* request,
                          grpc::ServerWriter<v1::ExportClipResponse>* writer) override;
  grpc::Status GetSkeleton(grpc::ServerContext* context, const v1::GetSkeletonRequest* request,
                           v1::GetSkeletonResponse* response) override;
  grpc::Status GetPoses(grpc::ServerContext* context, const v1::GetPosesRequest* request,
                        v1::StickFigures* response) override;

 private:
  v1::IngestService::Service& inner_;
  const CallGuards guards_;
};

// Being the registered service, it also gives SearchById its per-call arena.
class GuardedQueryService final : public QueryServiceBase {
 public:
  GuardedQueryService(QueryServiceBase* inner, CallGuards guards)
      : inner_(*inner), guards_(guards) {
    SetMessageAllocatorFor_SearchById(&search_by_id_messages_);
  }

  grpc::ServerUnaryReactor* SearchById(grpc::CallbackServerContext* context,
                                       const v1::SearchByIdRequest* request,
                                       v1::SearchResponse* response) override;
  grpc::Status SearchByExample(grpc::ServerContext* context,
                               grpc::ServerReader<v1::SearchByExampleRequest>* stream,
                               v1::SearchResponse* response) override;
  grpc::Status FindSegments(grpc::ServerContext* context, const v1::FindSegmentsRequest* request,
                            v1::FindSegmentsResponse* response) override;
  grpc::Status FindSegmentsByExample(grpc::ServerContext* context,
                                     grpc::ServerReader<v1::FindSegmentsByExampleRequest>* stream,
                                     v1::FindSegmentsResponse* response) override;

 private:
  QueryServiceBase& inner_;
  const CallGuards guards_;
  internal::ArenaMessageAllocator<v1::SearchByIdRequest, v1::SearchResponse> search_by_id_messages_;
};

class GuardedAdminService final : public v1::AdminService::Service {
 public:
  GuardedAdminService(v1::AdminService::Service* inner, CallGuards guards)
      : inner_(*inner), guards_(guards) {}

  grpc::Status TrainCodebook(grpc::ServerContext* context, const v1::TrainCodebookRequest* request,
                             v1::TrainCodebookResponse* response) override;
  grpc::Status GetStats(grpc::ServerContext* context, const v1::GetStatsRequest* request,
                        v1::GetStatsResponse* response) override;
  grpc::Status Backup(grpc::ServerContext* context, const v1::BackupRequest* request,
                      grpc::ServerWriter<v1::BackupResponse>* writer) override;

 private:
  v1::AdminService::Service& inner_;
  const CallGuards guards_;
};

// The three front ends over the three implementations, registered together.
class GuardedServices {
 public:
  GuardedServices(v1::IngestService::Service* ingest, QueryServiceBase* query,
                  v1::AdminService::Service* admin, CallGuards guards)
      : ingest_(ingest, guards), query_(query, guards), admin_(admin, guards) {}

  // The front ends must outlive the server built by `builder`.
  void RegisterWith(grpc::ServerBuilder& builder);

 private:
  GuardedIngestService ingest_;
  GuardedQueryService query_;
  GuardedAdminService admin_;
};

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_GUARDED_SERVICES_H_
