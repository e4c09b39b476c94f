// motionq.v1.QueryService over a MotionEngine: request validation and proto conversion only.
//
// Thread safety: as IngestServiceImpl. The engine must outlive the service.
#ifndef MOTIONQ_SERVER_QUERY_SERVICE_H_
#define MOTIONQ_SERVER_QUERY_SERVICE_H_

#include "motionq/v1/query.grpc.pb.h"
#include "server/motion_engine.h"

namespace motionq::server {

class QueryServiceImpl final : public v1::QueryService::Service {
 public:
  explicit QueryServiceImpl(MotionEngine* engine) : engine_(*engine) {}

  grpc::Status SearchById(grpc::ServerContext* context, const v1::SearchByIdRequest* request,
                          v1::SearchResponse* response) override;
  grpc::Status SearchByExample(grpc::ServerContext* context,
                               grpc::ServerReader<v1::SearchByExampleRequest>* stream,
                               v1::SearchResponse* response) override;

 private:
  MotionEngine& engine_;
};

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_QUERY_SERVICE_H_
