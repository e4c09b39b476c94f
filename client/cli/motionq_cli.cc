#include "client/cli/motionq_cli.h"

#include <algorithm>
#include <memory>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/channel.h"
#include "client/cli/command.h"
#include "client/cli/exit_code.h"
#include "client/cli/proto_text.h"

namespace motionq::cli {
namespace {

const std::vector<Command>& Commands() {
  static const auto* commands = new std::vector<Command>{
      UploadCommand(), UploadDirCommand(), GetCommand(),    ListCommand(),   DeleteCommand(),
      SearchCommand(), FindCommand(),      PlotCommand(),   ExportCommand(), ExportDirCommand(),
      TrainCommand(),  StatsCommand(),     BackupCommand(), HealthCommand(),
  };
  return *commands;
}

struct GlobalFlags {
  std::string server{client::kDefaultServerAddress};
  bool json = false;
  double deadline_seconds = 0;
  CLI::Option* deadline = nullptr;
  std::string token;
  std::string ca_file;
  std::string cert;
  std::string key;
};

void AddGlobalFlags(CommandLine& line, GlobalFlags* flags) {
  CLI::App& app = line.app();
  line.FallBackOn(AddText(app, "--server", &flags->server, "HOST:PORT", "server address"),
                  "MOTIONQ_SERVER");
  AddSwitch(app, "--json", &flags->json, "print one JSON object instead of text");
  flags->deadline = AddNumber(app, "--deadline", &flags->deadline_seconds, 0.001, 86400, "SECONDS",
                              "time limit of each call, retries included")
                        ->default_str("the command's");
  line.FallBackOn(
      AddText(app, "--token", &flags->token, "TOKEN", "bearer token sent with every call"),
      "MOTIONQ_TOKEN");
  line.FallBackOn(AddText(app, "--ca-file", &flags->ca_file, "PEM", "use TLS, trusting this CA"),
                  "MOTIONQ_CA_FILE");
  line.FallBackOn(AddText(app, "--cert", &flags->cert, "PEM", "client certificate for mutual TLS"),
                  "MOTIONQ_CERT");
  line.FallBackOn(AddText(app, "--key", &flags->key, "PEM", "its private key"), "MOTIONQ_KEY");
}

}  // namespace

int UsageError(CommandContext& context, absl::string_view message) {
  context.err << context.command_line->UsageError(message);
  return kExitUsage;
}

bool StopsBatch(const absl::Status& status) {
  return absl::IsUnavailable(status) || absl::IsUnauthenticated(status) ||
         absl::IsPermissionDenied(status) || absl::IsUnimplemented(status);
}

int ReportError(CommandContext& context, absl::string_view what, const absl::Status& status) {
  context.err << "motionq: " << what << ": " << absl::StatusCodeToString(status.code()) << ": "
              << status.message() << "\n";
  if (absl::IsUnavailable(status)) {
    context.err << "motionq: is motionq-server running at " << context.server_address
                << "? Set --server HOST:PORT or MOTIONQ_SERVER.\n";
  }
  if (context.json) {
    const Json error = {{"code", absl::StatusCodeToString(status.code())},
                        {"message", std::string(status.message())}};
    context.out << JsonText({{"error", error}}) << "\n";
  }
  return ExitCodeFor(status);
}

void AddFilterFlags(CLI::App& app, FilterFlags* flags, absl::string_view whose) {
  AddText(app, "--label", &flags->label, "LABEL", absl::StrCat(whose, " with this label"));
  AddText(app, "--subject", &flags->subject, "SUBJECT", absl::StrCat(whose, " of this subject"));
  AddTexts(app, "--tag", &flags->tags, "KEY=VALUE", absl::StrCat(whose, " with this tag"));
}

void AddExampleClipFlags(CLI::App& app, ExampleClipFlags* flags) {
  CLI::Option* asf = AddText(app, "--asf", &flags->asf, "FILE", "skeleton of the example AMC clip");
  CLI::Option* amc = AddText(app, "--amc", &flags->amc, "FILE", "example AMC clip");
  CLI::Option* bvh = AddText(app, "--bvh", &flags->bvh, "FILE", "example BVH clip");
  CLI::Option* fps =
      AddNumber(app, "--fps", &flags->fps, 1, 10000, "FPS", "frame rate of the example AMC clip");
  bvh->excludes(asf)->excludes(amc)->excludes(fps);
}

absl::Status CheckExampleClipFlags(const ExampleClipFlags& flags) {
  if (flags.bvh.empty() && flags.asf.empty() != flags.amc.empty()) {
    return absl::InvalidArgumentError("--asf and --amc go together");
  }
  return absl::OkStatus();
}

absl::StatusOr<std::vector<v1::Tag>> ParseTags(const std::vector<std::string>& texts) {
  std::vector<v1::Tag> tags;
  for (const std::string& text : texts) {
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

absl::StatusOr<v1::ClipFilter> ParseFilter(const FilterFlags& flags) {
  v1::ClipFilter filter;
  filter.set_label(flags.label);
  filter.set_subject(flags.subject);
  absl::StatusOr<std::vector<v1::Tag>> tags = ParseTags(flags.tags);
  if (!tags.ok()) return tags.status();
  for (v1::Tag& tag : *tags) *filter.add_tags() = std::move(tag);
  return filter;
}

int RunMotionq(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
               bool interactive) {
  CommandLine line("motionq [global options] COMMAND [options]",
                   "Client of motionq-server: uploads motion capture clips (ASF skeleton + AMC "
                   "motion), searches for similar motions and inspects the database.");
  GlobalFlags globals;
  AddGlobalFlags(line, &globals);
  line.app().footer(
      absl::StrCat("Run 'motionq COMMAND --help' for a command's options.\n\n", kExitCodeHelp));
  std::vector<CLI::App*> apps;
  std::vector<CommandRunner> runners;
  for (const Command& command : Commands()) {
    CLI::App& app = line.AddCommand(command.name, command.brief,
                                    absl::StrCat("motionq ", command.usage), command.summary);
    app.footer(absl::StrCat(
        "Default deadline of this command: ", absl::FormatDuration(command.default_deadline),
        ".\n\n", kExitCodeHelp));
    apps.push_back(&app);
    runners.push_back(command.declare(app));
  }
  // "motionq help" is "motionq --help".
  const std::vector<std::string> help = {"--help"};
  absl::StatusOr<CommandLine::Outcome> outcome =
      line.Parse(args.size() == 1 && args[0] == "help" ? help : args);
  if (!outcome.ok()) {
    err << line.UsageError(outcome.status().message());
    return kExitUsage;
  }
  if (*outcome == CommandLine::Outcome::kHelp) {
    out << line.Help();
    return kExitOk;
  }
  if (line.command() == nullptr) {
    err << line.UsageError("no command given");
    return kExitUsage;
  }
  const std::size_t index = std::find(apps.begin(), apps.end(), line.command()) - apps.begin();
  const Command& command = Commands()[index];

  client::ClientOptions options;
  options.deadline = globals.deadline->count() > 0 ? absl::Seconds(globals.deadline_seconds)
                                                   : command.default_deadline;
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel =
      client::CreateChannel({.target = globals.server,
                             .security = {.token = globals.token,
                                          .ca_file = globals.ca_file,
                                          .cert_file = globals.cert,
                                          .key_file = globals.key}});
  if (absl::IsInvalidArgument(channel.status())) {
    err << line.UsageError(channel.status().message());
    return kExitUsage;
  }
  if (!channel.ok()) {
    err << "motionq: " << absl::StatusCodeToString(channel.status().code()) << ": "
        << channel.status().message() << "\n";
    return ExitCodeFor(channel.status());
  }
  client::Client client(*std::move(channel), options);
  CommandContext context{client, globals.server, out, err, globals.json, interactive, &line};
  return runners[index](context);
}

}  // namespace motionq::cli
