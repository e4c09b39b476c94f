// The motionq command-line tool as a function, so that main() stays trivial.
//
// `args` excludes the program name. Global flags (--server, --json, --deadline, --help) may
// come before or after the command. Writes results to `out`, diagnostics to `err`; returns the
// exit code (exit_code.h). `interactive`: whether `out` is a terminal. Not thread-safe.
#ifndef MOTIONQ_CLIENT_CLI_MOTIONQ_CLI_H_
#define MOTIONQ_CLIENT_CLI_MOTIONQ_CLI_H_

#include <ostream>
#include <string>
#include <vector>

namespace motionq::cli {

int RunMotionq(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
               bool interactive);

}  // namespace motionq::cli

#endif  // MOTIONQ_CLIENT_CLI_MOTIONQ_CLI_H_
