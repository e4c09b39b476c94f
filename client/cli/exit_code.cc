#include "client/cli/exit_code.h"

namespace motionq::cli {

int ExitCodeFor(const absl::Status& status) {
  return status.ok() ? kExitOk : kExitStatusBase + static_cast<int>(status.code());
}

const absl::string_view kExitCodeHelp =
    "Exit codes:\n"
    "  0       success (health: the server is SERVING)\n"
    "  1       partly failed: some files of upload-dir or clips of export-dir failed;\n"
    "          health: not SERVING\n"
    "  2       usage error (unknown command or flag, missing or bad argument)\n"
    "  10+C    a call failed with gRPC status code C; local file errors use the same codes:\n"
    "          13 INVALID_ARGUMENT, 14 DEADLINE_EXCEEDED, 15 NOT_FOUND, 18 RESOURCE_EXHAUSTED,\n"
    "          19 FAILED_PRECONDITION, 23 INTERNAL, 24 UNAVAILABLE (server unreachable),\n"
    "          25 DATA_LOSS (a download did not match what the server announced)\n";

}  // namespace motionq::cli
