// The one place where absl::Status and grpc::Status are converted into each other.
//
// The numeric codes of the two are identical by design, so the conversion keeps the code and
// the message. Pure functions, thread-safe.
#ifndef MOTIONQ_SERVER_GRPC_STATUS_H_
#define MOTIONQ_SERVER_GRPC_STATUS_H_

#include <grpcpp/support/status.h>

#include "absl/status/status.h"

namespace motionq::server {

grpc::Status ToGrpcStatus(const absl::Status& status);
absl::Status ToAbslStatus(const grpc::Status& status);

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_GRPC_STATUS_H_
