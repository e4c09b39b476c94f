// The motionq CLI's exit codes. Constants and pure functions; thread-safe.
//
//   0       success (health: the server is SERVING)
//   1       the command ran but did not fully succeed: some files of upload-dir or clips of
//           export-dir failed, or health found the server not SERVING
//   2       usage error: unknown command or flag, missing or malformed argument
//   10 + c  a call failed with gRPC status code c (local file errors use the same codes,
//           e.g. a missing file is NOT_FOUND): 11 CANCELLED, 12 UNKNOWN, 13 INVALID_ARGUMENT,
//           14 DEADLINE_EXCEEDED, 15 NOT_FOUND, 16 ALREADY_EXISTS, 17 PERMISSION_DENIED,
//           18 RESOURCE_EXHAUSTED, 19 FAILED_PRECONDITION, 20 ABORTED, 21 OUT_OF_RANGE,
//           22 UNIMPLEMENTED, 23 INTERNAL, 24 UNAVAILABLE, 25 DATA_LOSS, 26 UNAUTHENTICATED
#ifndef MOTIONQ_CLIENT_CLI_EXIT_CODE_H_
#define MOTIONQ_CLIENT_CLI_EXIT_CODE_H_

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace motionq::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitPartialFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitStatusBase = 10;

// kExitOk for an OK status, else kExitStatusBase + its code.
int ExitCodeFor(const absl::Status& status);

// The exit-code paragraph of every --help text.
extern const absl::string_view kExitCodeHelp;

}  // namespace motionq::cli

#endif  // MOTIONQ_CLIENT_CLI_EXIT_CODE_H_
