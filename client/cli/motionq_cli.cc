#include "client/cli/motionq_cli.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "client/channel.h"
#include "client/cli/command.h"
#include "client/cli/exit_code.h"
#include "client/json_writer.h"

namespace motionq::cli {
namespace {

constexpr absl::string_view kShortUsage =
    "Usage: motionq [global options] COMMAND [options]\n"
    "Run 'motionq --help' for the commands.\n";

const std::vector<FlagSpec>& GlobalFlags() {
  static const auto* flags = new std::vector<FlagSpec>{
      {"server", '\0', "HOST:PORT",
       "server address (default: $MOTIONQ_SERVER, else 127.0.0.1:50051)"},
      {"json", '\0', "", "print one JSON object instead of text"},
      {"deadline", '\0', "SECONDS", "time limit of each call, retries included"},
      {"token", '\0', "TOKEN", "bearer token sent with every call (default: $MOTIONQ_TOKEN)"},
      {"ca-file", '\0', "PEM", "use TLS, trusting this CA (default: $MOTIONQ_CA_FILE)"},
      {"cert", '\0', "PEM", "client certificate for mutual TLS (default: $MOTIONQ_CERT)"},
      {"key", '\0', "PEM", "its private key (default: $MOTIONQ_KEY)"},
      {"help", 'h', "", "show this help and exit"},
  };
  return *flags;
}

const std::vector<Command>& Commands() {
  static const auto* commands = new std::vector<Command>{
      UploadCommand(), UploadDirCommand(), GetCommand(),   ListCommand(),  DeleteCommand(),
      SearchCommand(), PlotCommand(),      TrainCommand(), StatsCommand(), HealthCommand(),
  };
  return *commands;
}

std::string MainHelp() {
  std::string text =
      "Usage: motionq [global options] COMMAND [options]\n"
      "\n"
      "Client of motionq-server: uploads motion capture clips (ASF skeleton + AMC motion),\n"
      "searches for similar motions and inspects the database.\n"
      "\n"
      "Commands:\n";
  for (const Command& command : Commands()) {
    absl::StrAppendFormat(&text, "  %-11s %s\n", command.name, command.brief);
  }
  absl::StrAppend(&text, "\nGlobal options (before or after the command):\n",
                  FlagHelp(GlobalFlags()),
                  "\nRun 'motionq COMMAND --help' for a command's options.\n\n", kExitCodeHelp);
  return text;
}

// `paragraph` broken into lines of at most `width` characters at spaces.
std::string Wrap(const std::string& paragraph, std::size_t width) {
  std::string text, line;
  for (absl::string_view word : absl::StrSplit(paragraph, ' ', absl::SkipEmpty())) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      absl::StrAppend(&text, line, "\n");
      line.clear();
    }
    absl::StrAppend(&line, line.empty() ? "" : " ", word);
  }
  absl::StrAppend(&text, line, "\n");
  return text;
}

std::string CommandHelp(const Command& command) {
  std::string text =
      absl::StrCat("Usage: motionq ", command.usage, "\n\n", Wrap(command.summary, 78));
  if (!command.flags.empty()) absl::StrAppend(&text, "\nOptions:\n", FlagHelp(command.flags));
  absl::StrAppend(&text, "\nGlobal options:\n", FlagHelp(GlobalFlags()),
                  absl::StrFormat("  (default deadline of this command: %s)\n",
                                  absl::FormatDuration(command.default_deadline)),
                  "\n", kExitCodeHelp);
  return text;
}

// The first argument that is neither a global flag nor a global flag's value.
int FindCommandIndex(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--") return i + 1 < args.size() ? static_cast<int>(i + 1) : -1;
    if (arg.size() < 2 || arg[0] != '-') return static_cast<int>(i);
    if (arg.find('=') != std::string::npos) continue;
    for (const FlagSpec& spec : GlobalFlags()) {
      if (!spec.value_name.empty() && arg == "--" + spec.name) ++i;
    }
  }
  return -1;
}

}  // namespace

namespace {

int PrintUsageError(const Command& command, std::ostream& err, absl::string_view message) {
  err << "motionq " << command.name << ": " << message << "\n"
      << "Usage: motionq " << command.usage << "\n"
      << "Run 'motionq " << command.name << " --help' for details.\n";
  return kExitUsage;
}

}  // namespace

int UsageError(CommandContext& context, absl::string_view message) {
  return PrintUsageError(*context.command, context.err, message);
}

int ReportError(CommandContext& context, absl::string_view what, const absl::Status& status) {
  context.err << "motionq: " << what << ": " << absl::StatusCodeToString(status.code()) << ": "
              << status.message() << "\n";
  if (absl::IsUnavailable(status)) {
    context.err << "motionq: is motionq-server running at " << context.server_address
                << "? Set --server HOST:PORT or MOTIONQ_SERVER.\n";
  }
  if (context.json) {
    client::JsonWriter json;
    json.BeginObject()
        .Key("error")
        .BeginObject()
        .Key("code")
        .String(absl::StatusCodeToString(status.code()))
        .Key("message")
        .String(status.message())
        .EndObject()
        .EndObject();
    context.out << json.text() << "\n";
  }
  return ExitCodeFor(status);
}

absl::StatusOr<std::vector<v1::Tag>> ParseTags(const ParsedArgs& args) {
  std::vector<v1::Tag> tags;
  for (const std::string& text : args.GetAll("tag")) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("--tag: expected KEY=VALUE with a non-empty KEY, got \"", text, "\""));
    }
    v1::Tag& tag = tags.emplace_back();
    tag.set_key(text.substr(0, eq));
    tag.set_value(text.substr(eq + 1));
  }
  return tags;
}

absl::StatusOr<v1::ClipFilter> ParseFilter(const ParsedArgs& args) {
  v1::ClipFilter filter;
  filter.set_label(args.Get("label"));
  filter.set_subject(args.Get("subject"));
  absl::StatusOr<std::vector<v1::Tag>> tags = ParseTags(args);
  if (!tags.ok()) return tags.status();
  for (v1::Tag& tag : *tags) *filter.add_tags() = std::move(tag);
  return filter;
}

absl::StatusOr<std::string> ReadTextFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return absl::ErrnoToStatus(errno, absl::StrCat("cannot open ", path));
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) return absl::ErrnoToStatus(errno, absl::StrCat("cannot read ", path));
  return text.str();
}

absl::Status WriteTextFile(const std::string& path, absl::string_view text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) return absl::ErrnoToStatus(errno, absl::StrCat("cannot write ", path));
  file.write(text.data(), static_cast<std::streamsize>(text.size()));
  file.close();
  if (!file) return absl::ErrnoToStatus(errno, absl::StrCat("cannot write ", path));
  return absl::OkStatus();
}

int RunMotionq(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
               bool interactive) {
  const int command_index = FindCommandIndex(args);
  if (command_index < 0) {
    absl::StatusOr<ParsedArgs> globals = ParseFlags(GlobalFlags(), args);
    if (globals.ok() && globals->Has("help")) {
      out << MainHelp();
      return kExitOk;
    }
    err << "motionq: " << (globals.ok() ? "no command given" : globals.status().message()) << "\n"
        << kShortUsage;
    return kExitUsage;
  }
  const std::string& name = args[command_index];
  const Command* command = nullptr;
  for (const Command& candidate : Commands()) {
    if (candidate.name == name) command = &candidate;
  }
  if (command == nullptr) {
    if (name == "help") {
      out << MainHelp();
      return kExitOk;
    }
    err << "motionq: unknown command \"" << name << "\"\n" << kShortUsage;
    return kExitUsage;
  }

  std::vector<FlagSpec> specs = command->flags;
  specs.insert(specs.end(), GlobalFlags().begin(), GlobalFlags().end());
  std::vector<std::string> rest = args;
  rest.erase(rest.begin() + command_index);
  // Arguments after a "--" that preceded the command stay positional.
  if (command_index > 0 && args[command_index - 1] == "--") {
    rest.erase(rest.begin() + command_index - 1);
  }
  absl::StatusOr<ParsedArgs> parsed = ParseFlags(specs, rest);

  if (!parsed.ok()) return PrintUsageError(*command, err, parsed.status().message());
  if (parsed->Has("help")) {
    out << CommandHelp(*command);
    return kExitOk;
  }

  const std::string server = client::ResolveServerAddress(parsed->Get("server"));
  client::ClientOptions options;
  options.deadline = command->default_deadline;
  absl::StatusOr<double> deadline_seconds = parsed->GetDouble("deadline", 0, 0.001, 86400);
  if (!deadline_seconds.ok()) {
    return PrintUsageError(*command, err, deadline_seconds.status().message());
  }
  const auto flag_or_env = [&](const char* flag, const char* variable) {
    if (parsed->Has(flag)) return parsed->Get(flag);
    const char* value = std::getenv(variable);
    return std::string(value != nullptr ? value : "");
  };
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel =
      client::CreateChannel({.target = server,
                             .security = {.token = flag_or_env("token", "MOTIONQ_TOKEN"),
                                          .ca_file = flag_or_env("ca-file", "MOTIONQ_CA_FILE"),
                                          .cert_file = flag_or_env("cert", "MOTIONQ_CERT"),
                                          .key_file = flag_or_env("key", "MOTIONQ_KEY")}});
  if (absl::IsInvalidArgument(channel.status())) {
    return PrintUsageError(*command, err, channel.status().message());
  }
  if (!channel.ok()) {
    err << "motionq: " << absl::StatusCodeToString(channel.status().code()) << ": "
        << channel.status().message() << "\n";
    return ExitCodeFor(channel.status());
  }
  if (parsed->Has("deadline")) options.deadline = absl::Seconds(*deadline_seconds);
  client::Client client(*std::move(channel), options);
  CommandContext context{client, server, out, err, parsed->Has("json"), interactive, command};
  return command->run(context, *parsed);
}

}  // namespace motionq::cli
