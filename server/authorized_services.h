// Token-checking front ends for the motionq services: each method checks the caller's token
// (server/auth.h) for the role it needs and only then hands the call to the wrapped
// implementation, so an unauthorised call never reaches the engine (nothing read, nothing
// stored). Register these instead of the implementations when the server has a tokens file.
//
//   read:  QueryService (SearchById, SearchByExample), IngestService.GetClip, .ListClips
//   write: IngestService.RegisterSkeleton, .UploadClip, .DeleteClip, AdminService (all)
//
// The health and reflection services are not wrapped and stay open.
//
// Thread safety: as the wrapped services; the wrapped service and the token table must outlive
// the wrapper.
#ifndef MOTIONQ_SERVER_AUTHORIZED_SERVICES_H_
#define MOTIONQ_SERVER_AUTHORIZED_SERVICES_H_

#include "motionq/v1/admin.grpc.pb.h"
#include "motionq/v1/ingest.grpc.pb.h"
#include "motionq/v1/query.grpc.pb.h"
#include "server/auth.h"

namespace motionq::server {

class AuthorizedIngestService final : public v1::IngestService::Service {
 public:
  AuthorizedIngestService(v1::IngestService::Service* inner, const TokenTable* tokens)
      : inner_(*inner), tokens_(*tokens) {}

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

 private:
  v1::IngestService::Service& inner_;
  const TokenTable& tokens_;
};

class AuthorizedQueryService final : public v1::QueryService::Service {
 public:
  AuthorizedQueryService(v1::QueryService::Service* inner, const TokenTable* tokens)
      : inner_(*inner), tokens_(*tokens) {}

  grpc::Status SearchById(grpc::ServerContext* context, const v1::SearchByIdRequest* request,
                          v1::SearchResponse* response) override;
  grpc::Status SearchByExample(grpc::ServerContext* context,
                               grpc::ServerReader<v1::SearchByExampleRequest>* stream,
                               v1::SearchResponse* response) override;

 private:
  v1::QueryService::Service& inner_;
  const TokenTable& tokens_;
};

class AuthorizedAdminService final : public v1::AdminService::Service {
 public:
  AuthorizedAdminService(v1::AdminService::Service* inner, const TokenTable* tokens)
      : inner_(*inner), tokens_(*tokens) {}

  grpc::Status TrainCodebook(grpc::ServerContext* context, const v1::TrainCodebookRequest* request,
                             v1::TrainCodebookResponse* response) override;
  grpc::Status GetStats(grpc::ServerContext* context, const v1::GetStatsRequest* request,
                        v1::GetStatsResponse* response) override;

 private:
  v1::AdminService::Service& inner_;
  const TokenTable& tokens_;
};

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_AUTHORIZED_SERVICES_H_
