// What each motionq RPC needs before its implementation may run, in one table: the role the
// caller's token must grant (server/auth.h) and whether the call is a clip stream, bounded by
// UploadAdmission. The service front ends (server/guarded_services.h) look every call up here;
// tests/server/auth_test.cc checks that the table names every method of the three services.
//
//   read:  QueryService (all: SearchById, SearchByExample, FindSegments,
//          FindSegmentsByExample), IngestService.GetClip, .ListClips, .ExportClip, .GetSkeleton,
//          .GetPoses
//   write: IngestService.RegisterSkeleton, .UploadClip, .DeleteClip, AdminService (all, Backup
//          included: a backup is the whole database, stats describe it)
//
// The health and reflection services have no entry: they are not guarded and stay open.
// Constants and a pure function; thread-safe.
#ifndef MOTIONQ_SERVER_CALL_POLICY_H_
#define MOTIONQ_SERVER_CALL_POLICY_H_

#include <span>
#include <string_view>

#include "server/auth.h"

namespace motionq::server {

struct CallPolicy {
  std::string_view method;  // "/motionq.v1.Service/Method", as gRPC names it
  Role role;
  bool clip_stream;  // takes a place in the UploadAdmission bound while it runs
};

// Every guarded method, once.
std::span<const CallPolicy> CallPolicies();

// The policy of `method`; nullptr for a method the table does not name.
const CallPolicy* FindCallPolicy(std::string_view method);

}  // namespace motionq::server

#endif  // MOTIONQ_SERVER_CALL_POLICY_H_
