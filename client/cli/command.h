// What every motionq CLI command shares: its description (name, usage, flags) and the context
// it runs in (client, output streams, output mode). Commands print text or, with --json, one
// JSON object on `out`; diagnostics go to `err`. A command returns its exit code (exit_code.h)
// and reports failures itself through ReportError. Not thread-safe.
#ifndef MOTIONQ_CLIENT_CLI_COMMAND_H_
#define MOTIONQ_CLIENT_CLI_COMMAND_H_

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "client/motionq_client.h"
#include "motionq/v1/common.pb.h"
#include "util/command_line.h"
#include "util/file.h"

namespace motionq::cli {

struct CommandContext {
  client::Client& client;
  std::string server_address;
  std::ostream& out;
  std::ostream& err;
  bool json = false;
  // Whether `out` is a terminal (progress bars redraw in place only there).
  bool interactive = false;
  // The parsed command line, for the command's usage line in error messages.
  const CommandLine* command_line = nullptr;
};

// Runs a command whose flags have been parsed; returns the exit code.
using CommandRunner = std::function<int(CommandContext& context)>;

struct Command {
  std::string name;
  std::string brief;    // one line for the command list
  std::string usage;    // after "motionq ", e.g. "get ID"
  std::string summary;  // one paragraph for the command's --help
  // Deadline when --deadline is not given.
  absl::Duration default_deadline = absl::Seconds(30);
  // Adds the command's flags to `app`, bound to variables the returned runner owns.
  std::function<CommandRunner(CLI::App& app)> declare;
};

// Prints `message` and the command's usage line on `err`; returns kExitUsage.
int UsageError(CommandContext& context, absl::string_view message);

// Prints "motionq: <what>: <CODE>: <message>" on `err` (with a hint for an unreachable server)
// and, with --json, {"error": {"code", "message"}} on `out`; returns ExitCodeFor(status).
int ReportError(CommandContext& context, absl::string_view what, const absl::Status& status);

// Whether a failure is about the connection or the caller's rights rather than one item, so
// that the rest of a batch would fail the same way and should not be tried.
bool StopsBatch(const absl::Status& status);

// The filter flags --label, --subject and the repeatable --tag KEY=VALUE; `whose` completes
// their help ("only hits").
struct FilterFlags {
  std::string label;
  std::string subject;
  std::vector<std::string> tags;
};
void AddFilterFlags(CLI::App& app, FilterFlags* flags, absl::string_view whose);
// KEY=VALUE texts as Tag messages; INVALID_ARGUMENT naming --tag for a malformed one.
absl::StatusOr<std::vector<v1::Tag>> ParseTags(const std::vector<std::string>& texts);
// The filter flags as a filter.
absl::StatusOr<v1::ClipFilter> ParseFilter(const FilterFlags& flags);

// The example-clip flags of the commands that search by an unstored clip: --asf with --amc
// (and --fps), or --bvh.
struct ExampleClipFlags {
  std::string asf;
  std::string amc;
  std::string bvh;
  double fps = 120;

  bool given() const { return !asf.empty() || !amc.empty() || !bvh.empty(); }
  const std::string& clip_path() const { return bvh.empty() ? amc : bvh; }
  std::string clip_name() const { return std::filesystem::path(clip_path()).filename().string(); }
};
void AddExampleClipFlags(CLI::App& app, ExampleClipFlags* flags);
// INVALID_ARGUMENT when only one of --asf and --amc is given.
absl::Status CheckExampleClipFlags(const ExampleClipFlags& flags);

// Fills an example's first message (ExampleMetadata, SegmentExampleMetadata): its name and
// format, and for AMC the skeleton's text read from --asf and the frame rate. Fails as
// ReadFile when --asf cannot be read.
template <typename ExampleMetadata>
absl::Status DescribeExampleClip(const ExampleClipFlags& flags, ExampleMetadata* metadata) {
  metadata->set_name(flags.clip_name());
  if (!flags.bvh.empty()) {
    metadata->set_format(v1::CLIP_FORMAT_BVH);
    return absl::OkStatus();
  }
  absl::StatusOr<std::string> asf_text = ReadFile(flags.asf);
  if (!asf_text.ok()) return asf_text.status();
  metadata->set_asf_text(*std::move(asf_text));
  metadata->set_fps(flags.fps);
  return absl::OkStatus();
}

// The commands, grouped by file.
Command UploadCommand();
Command UploadDirCommand();
Command GetCommand();
Command ListCommand();
Command DeleteCommand();
Command SearchCommand();
Command FindCommand();
Command TrainCommand();
Command StatsCommand();
Command HealthCommand();
Command PlotCommand();
Command BackupCommand();
Command ExportCommand();
Command ExportDirCommand();

}  // namespace motionq::cli

#endif  // MOTIONQ_CLIENT_CLI_COMMAND_H_
