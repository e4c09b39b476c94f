#include "server/call_policy.h"

namespace motionq::server {
namespace {

constexpr CallPolicy kCallPolicies[] = {
    {"/motionq.v1.IngestService/RegisterSkeleton", Role::kWrite, false},
    {"/motionq.v1.IngestService/UploadClip", Role::kWrite, true},
    {"/motionq.v1.IngestService/GetClip", Role::kRead, false},
    {"/motionq.v1.IngestService/ListClips", Role::kRead, false},
    {"/motionq.v1.IngestService/DeleteClip", Role::kWrite, false},
    {"/motionq.v1.IngestService/ExportClip", Role::kRead, false},
    {"/motionq.v1.IngestService/GetSkeleton", Role::kRead, false},
    {"/motionq.v1.IngestService/GetPoses", Role::kRead, false},
    {"/motionq.v1.QueryService/SearchById", Role::kRead, false},
    {"/motionq.v1.QueryService/SearchByExample", Role::kRead, true},
    {"/motionq.v1.QueryService/FindSegments", Role::kRead, false},
    {"/motionq.v1.QueryService/FindSegmentsByExample", Role::kRead, true},
    {"/motionq.v1.AdminService/TrainCodebook", Role::kWrite, false},
    {"/motionq.v1.AdminService/GetStats", Role::kWrite, false},
    {"/motionq.v1.AdminService/Backup", Role::kWrite, false},
};

}  // namespace

std::span<const CallPolicy> CallPolicies() { return kCallPolicies; }

const CallPolicy* FindCallPolicy(std::string_view method) {
  for (const CallPolicy& policy : kCallPolicies) {
    if (policy.method == method) return &policy;
  }
  return nullptr;
}

}  // namespace motionq::server
