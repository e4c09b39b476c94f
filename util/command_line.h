// The command line of every motionq binary (the server, the motionq CLI, the tools and the
// benchmarks), on CLI11, so that each parses, checks and documents its flags the same way:
//
//  * Flags are kebab-case long names, "--name value" or "--name=value", some with a one-letter
//    alias ("-k 5"); "--" ends the flags. A flag given twice keeps its last value, except a
//    repeatable one (AddTexts), which keeps them all.
//  * Old spellings: a flag's first long name is its spelling; any further long names in `names`
//    ("--rerank-candidates,--rerank_candidates") are old spellings, still accepted and named as
//    such in --help. A choice's old value names come from its OptionName table.
//  * Values are checked as they are parsed, by the Add* functions below. A bad value, an unknown
//    flag, a missing value or a stray argument makes Parse return INVALID_ARGUMENT with a message
//    naming the flag ("--top-k: expected an integer from 1 to 1000, got \"0\"").
//  * A flag may fall back on an environment variable when the command line does not give it
//    (FallBackOn); a variable set to the empty string counts as unset. A bad value there is
//    INVALID_ARGUMENT naming the variable.
//  * --help (-h) makes Parse return kHelp; Help() is then the text of the command asked about:
//    its usage line and summary, its commands, and every flag with its value name, help,
//    default, environment variable and old spellings.
//
// Parse never throws: CLI11's exceptions stay inside command_line.cc. The Add* functions bind
// caller-owned variables, which must outlive the parse; they throw only on a programming error
// (two flags of one name), as CLI11 does.
//
// Not thread-safe: a CommandLine and the variables it binds belong to one thread.
#ifndef MOTIONQ_UTIL_COMMAND_LINE_H_
#define MOTIONQ_UTIL_COMMAND_LINE_H_

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "util/option_names.h"

namespace motionq {

// Looks up an environment variable; nullopt when it is not set.
using Getenv = std::function<std::optional<std::string>(const std::string& name)>;
// The process environment (std::getenv).
std::optional<std::string> ProcessEnvironment(const std::string& name);

class CommandLine {
 public:
  enum class Outcome { kRun, kHelp };

  // `usage` follows "Usage: " in --help ("motionq-eval --labels FILE.tsv --data DIR [options]"),
  // `summary` is the paragraph below it.
  CommandLine(std::string usage, std::string summary);
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;
  ~CommandLine();

  // The top-level command, to add flags to.
  CLI::App& app() { return *app_; }

  // A subcommand ("motionq search ..."): its own flags follow its name, the top-level flags may
  // come before or after it. `brief` is its line in the top-level --help.
  CLI::App& AddCommand(const std::string& name, const std::string& brief, std::string usage,
                       std::string summary);

  // `option` takes the value of the environment variable `variable` when the command line does
  // not give it. Such an option must not be required().
  void FallBackOn(CLI::Option* option, std::string variable);

  // `args` excludes the program name.
  absl::StatusOr<Outcome> Parse(const std::vector<std::string>& args,
                                const Getenv& getenv = ProcessEnvironment);
  absl::StatusOr<Outcome> Parse(int argc, const char* const* argv,
                                const Getenv& getenv = ProcessEnvironment);

  // Parse for a binary's main(): prints the help text on stdout or a usage error on stderr and
  // returns the exit status to end with (0 or 2), or nullopt when the binary should run.
  std::optional<int> ParseMain(int argc, const char* const* argv);

  // The subcommand the parsed arguments named; nullptr if none.
  CLI::App* command() const;
  // The --help text of command(), or of the top-level command without one.
  std::string Help() const;
  // The usage line (after "Usage: ") of `app`, this command line's top level or one of its
  // subcommands.
  const std::string& Usage(const CLI::App& app) const;
  // What a binary prints on a usage error: "PROGRAM [COMMAND]: MESSAGE", the usage line of
  // command() (or of the top level) and where to find more. PROGRAM is the first word of the
  // top-level usage line.
  std::string UsageError(absl::string_view message) const;

  // What the help formatter needs to know beyond CLI11's options (internal).
  struct Annotations {
    std::map<const CLI::App*, std::string> usage;
    std::map<const CLI::App*, std::string> summary;
    std::map<const CLI::Option*, std::string> variable;
  };

 private:
  std::unique_ptr<CLI::App> app_;
  std::shared_ptr<Annotations> annotations_;
  std::vector<std::pair<CLI::Option*, std::string>> fallbacks_;
};

// A text value; `value_name` names it in --help ("FILE", "HOST:PORT").
CLI::Option* AddText(CLI::App& app, const std::string& names, std::string* value,
                     const std::string& value_name, const std::string& help);
// A repeatable text value (one per occurrence: "--tag a=1 --tag b=2").
CLI::Option* AddTexts(CLI::App& app, const std::string& names, std::vector<std::string>* values,
                      const std::string& value_name, const std::string& help);
// A decimal integer in [min, max].
CLI::Option* AddInteger(CLI::App& app, const std::string& names, std::int64_t* value,
                        std::int64_t min, std::int64_t max, const std::string& value_name,
                        const std::string& help);
CLI::Option* AddInteger(CLI::App& app, const std::string& names, int* value, int min, int max,
                        const std::string& value_name, const std::string& help);
CLI::Option* AddInteger(CLI::App& app, const std::string& names, std::uint64_t* value,
                        std::uint64_t min, std::uint64_t max, const std::string& value_name,
                        const std::string& help);
// A finite number in [min, max].
CLI::Option* AddNumber(CLI::App& app, const std::string& names, double* value, double min,
                       double max, const std::string& value_name, const std::string& help);
// A switch: "--name" sets it, "--name=false" (or off, no, 0) clears it.
CLI::Option* AddSwitch(CLI::App& app, const std::string& names, bool* value,
                       const std::string& help);
// A value that is on or off ("on", "off", "true", "false", "1", "0").
CLI::Option* AddOnOff(CLI::App& app, const std::string& names, bool* value,
                      const std::string& help);
// One of `choices` (or an old name of one, stored as its name); --help lists them after `help`.
CLI::Option* AddChoice(CLI::App& app, const std::string& names, std::string* value,
                       std::span<const OptionName> choices, const std::string& value_name,
                       const std::string& help);
// A positional argument (named `value_name` in --help).
CLI::Option* AddPositional(CLI::App& app, const std::string& value_name, std::string* value,
                           const std::string& help);

}  // namespace motionq

#endif  // MOTIONQ_UTIL_COMMAND_LINE_H_
