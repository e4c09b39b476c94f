// motionq.v1.QueryService over a MotionEngine: request validation and proto conversion only.
//
// SearchById reads only memory (the engine's index), so it runs on gRPC's callback path, in the
// thread that read the request, as the health check does, instead of being handed to a thread
// of the sync pool (a wake-up per call). It holds that thread for the search: tens of
// microseconds for a usual top_k. SearchByExample reads a client stream and quantizes it, so it
// keeps the sync pool. FindSegments scans every stored window (milliseconds), so it keeps the
// sync pool too.
//
// Thread safety: as IngestServiceImpl. The engine must outlive the service.
#ifndef MOTIONQ_SERVER_QUERY_SERVICE_H_
#define MOTIONQ_SERVER_QUERY_SERVICE_H_

#include "engine/motion_engine.h"
#include "motionq/v1/query.grpc.pb.h"

namespace motionq::server {

// The method shapes every QueryService front end shares.
using QueryServiceBase = v1::QueryService::WithCallbackMethod_SearchById<v1::QueryService::Service>;

class QueryServiceImpl final : public QueryServiceBase {
 public:
  explicit QueryServiceImpl(engine::MotionEngine* engine) : engine_(*engine) {}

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
  engine::MotionEngine& engine_;
};

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_QUERY_SERVICE_H_
