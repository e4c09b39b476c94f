#include "util/command_line.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"

namespace motionq {
namespace {

// Help text is wrapped to this many columns; a flag's name column is at most this wide.
constexpr std::size_t kHelpWidth = 100;
constexpr std::size_t kMaxNameColumn = 30;

// `text` broken at spaces into lines of at most `width` columns (a longer word gets a line of
// its own), each but the first indented by `indent` spaces.
std::string Wrap(const std::string& text, std::size_t width, std::size_t indent) {
  std::string out, line;
  for (absl::string_view word : absl::StrSplit(text, ' ', absl::SkipEmpty())) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      absl::StrAppend(&out, line, "\n", std::string(indent, ' '));
      line.clear();
    }
    absl::StrAppend(&line, line.empty() ? "" : " ", word);
  }
  return out + line;
}

bool IsHelpFlag(const CLI::App& app, const CLI::Option* option) {
  return option == app.get_help_ptr() ||
         (app.get_parent() != nullptr && option == app.get_parent()->get_help_ptr());
}

// "  -k, --top-k N" or "      --json".
std::string OptionNameColumn(const CLI::Option& option) {
  std::string text = option.get_snames().empty()
                         ? std::string("    ")
                         : absl::StrCat("-", option.get_snames().front(), ", ");
  absl::StrAppend(&text, "--", option.get_lnames().front());
  if (option.get_type_size() != 0) absl::StrAppend(&text, " ", option.get_type_name());
  return absl::StrCat("  ", text);
}

std::string OptionDescription(const CLI::Option& option,
                              const CommandLine::Annotations& annotations) {
  std::vector<std::string> notes;
  const std::string default_text = option.get_default_str();
  const bool is_switch = option.get_type_size() == 0;
  if (!default_text.empty() && (!is_switch || default_text == "true")) {
    notes.push_back(absl::StrCat("default: ", default_text));
  }
  if (auto it = annotations.variable.find(&option); it != annotations.variable.end()) {
    notes.push_back(absl::StrCat("environment: ", it->second));
  }
  const std::vector<std::string>& long_names = option.get_lnames();
  for (std::size_t i = 1; i < long_names.size(); ++i) {
    notes.push_back(absl::StrCat("old spelling --", long_names[i], " still accepted"));
  }
  std::string text = option.get_description();
  if (!notes.empty()) absl::StrAppend(&text, " (", absl::StrJoin(notes, "; "), ")");
  return text;
}

void AppendOptions(std::string* out, const std::string& title,
                   const std::vector<const CLI::Option*>& options, std::size_t name_width,
                   const CommandLine::Annotations& annotations) {
  if (options.empty()) return;
  absl::StrAppend(out, "\n", title, ":\n");
  for (const CLI::Option* option : options) {
    std::string name = OptionNameColumn(*option);
    std::string line = name;
    if (name.size() > name_width) {
      absl::StrAppend(&line, "\n", std::string(name_width + 2, ' '));
    } else {
      line.append(name_width + 2 - name.size(), ' ');
    }
    absl::StrAppend(
        out, line,
        Wrap(OptionDescription(*option, annotations), kHelpWidth - name_width - 2, name_width + 2),
        "\n");
  }
}

std::vector<const CLI::Option*> ListedOptions(const CLI::App& app, bool with_help) {
  return app.get_options([&app, with_help](const CLI::Option* option) {
    return option->nonpositional() && !option->get_lnames().empty() &&
           (with_help || !IsHelpFlag(app, option));
  });
}

std::string FormatHelp(const CLI::App& app, const CommandLine::Annotations& annotations) {
  std::string out;
  if (auto it = annotations.usage.find(&app); it != annotations.usage.end()) {
    absl::StrAppend(&out, "Usage: ", it->second, "\n");
  }
  if (auto it = annotations.summary.find(&app); it != annotations.summary.end()) {
    absl::StrAppend(&out, "\n", Wrap(it->second, 80, 0), "\n");
  }
  const std::vector<const CLI::App*> commands =
      app.get_subcommands([](const CLI::App* command) { return !command->get_name().empty(); });
  if (!commands.empty()) {
    absl::StrAppend(&out, "\nCommands:\n");
    std::size_t width = 0;
    for (const CLI::App* command : commands) width = std::max(width, command->get_name().size());
    for (const CLI::App* command : commands) {
      absl::StrAppendFormat(&out, "  %-*s  %s\n", static_cast<int>(width), command->get_name(),
                            command->get_description());
    }
  }
  const CLI::App* parent = app.get_parent();
  const std::vector<const CLI::Option*> own = ListedOptions(app, /*with_help=*/true);
  const std::vector<const CLI::Option*> inherited =
      parent != nullptr ? ListedOptions(*parent, /*with_help=*/false)
                        : std::vector<const CLI::Option*>{};
  std::size_t name_width = 0;
  for (const auto* list : {&own, &inherited}) {
    for (const CLI::Option* option : *list) {
      const std::size_t width = OptionNameColumn(*option).size();
      if (width <= kMaxNameColumn) name_width = std::max(name_width, width);
    }
  }
  AppendOptions(&out, commands.empty() ? "Options" : "Global options (before or after the command)",
                own, name_width, annotations);
  AppendOptions(&out, "Global options", inherited, name_width, annotations);
  if (!app.get_footer().empty()) absl::StrAppend(&out, "\n", app.get_footer());
  return out;
}

// CLI11's "--top-k: message" with the flag replaced by `source`.
std::string MessageFrom(const CLI::Error& error, const CLI::Option& option,
                        const std::string& source) {
  std::string message = error.what();
  const std::string prefix = option.get_name() + ": ";
  if (message.rfind(prefix, 0) == 0) message.erase(0, prefix.size());
  return absl::StrCat(source, ": ", message);
}

// CLI11's "--server: 1 required HOST:PORT missing" as "--server needs a value (HOST:PORT)";
// other mismatches as they are.
std::string MissingValueMessage(const std::string& message) {
  const std::size_t colon = message.find(": ");
  const std::size_t required = message.find(" required ");
  const std::size_t missing = message.rfind(" missing");
  if (colon == std::string::npos || required == std::string::npos || missing == std::string::npos ||
      missing + 8 != message.size() || required > missing) {
    return message;
  }
  const std::size_t type = required + 10;
  return absl::StrCat(message.substr(0, colon), " needs a value (",
                      message.substr(type, missing - type), ")");
}

// `check(text)` returns "" for a good value (which it may rewrite into the form CLI11 converts)
// or why it is not one.
using ValueCheck = std::function<std::string(std::string& text)>;

template <typename T>
CLI::Option* AddChecked(CLI::App& app, const std::string& names, T* value,
                        const std::string& value_name, const std::string& help, ValueCheck check) {
  return app.add_option(names, *value, help)
      ->type_name(value_name)
      ->capture_default_str()
      ->transform(CLI::Validator(std::move(check), ""));
}

template <typename T>
CLI::Option* AddIntegerOf(CLI::App& app, const std::string& names, T* value, T min, T max,
                          const std::string& value_name, const std::string& help) {
  return AddChecked(app, names, value, value_name, help, [min, max](std::string& text) {
    T parsed;
    if (absl::SimpleAtoi(text, &parsed) && parsed >= min && parsed <= max) return std::string();
    if (max == std::numeric_limits<T>::max()) {
      return absl::StrCat("expected an integer of at least ", min, ", got \"", text, "\"");
    }
    return absl::StrCat("expected an integer from ", min, " to ", max, ", got \"", text, "\"");
  });
}

}  // namespace

std::optional<std::string> ProcessEnvironment(const std::string& name) {
  const char* value = std::getenv(name.c_str());
  if (value == nullptr) return std::nullopt;
  return std::string(value);
}

CommandLine::CommandLine(std::string usage, std::string summary)
    : app_(std::make_unique<CLI::App>()), annotations_(std::make_shared<Annotations>()) {
  annotations_->usage[app_.get()] = std::move(usage);
  annotations_->summary[app_.get()] = std::move(summary);
  app_->set_help_flag("-h,--help", "show this help and exit");
  // The top-level flags after a subcommand's name; stray arguments reported by Parse, in order.
  app_->fallthrough();
  app_->allow_extras();
  app_->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

CommandLine::~CommandLine() = default;

CLI::App& CommandLine::AddCommand(const std::string& name, const std::string& brief,
                                  std::string usage, std::string summary) {
  CLI::App* command = app_->add_subcommand(name, brief);
  annotations_->usage[command] = std::move(usage);
  annotations_->summary[command] = std::move(summary);
  return *command;
}

void CommandLine::FallBackOn(CLI::Option* option, std::string variable) {
  annotations_->variable[option] = variable;
  fallbacks_.emplace_back(option, std::move(variable));
}

absl::StatusOr<CommandLine::Outcome> CommandLine::Parse(int argc, const char* const* argv,
                                                        const Getenv& getenv) {
  return Parse(std::vector<std::string>(argv + std::min(argc, 1), argv + argc), getenv);
}

absl::StatusOr<CommandLine::Outcome> CommandLine::Parse(const std::vector<std::string>& args,
                                                        const Getenv& getenv) {
  // CLI11 takes the arguments from the back of the vector.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app_->parse(reversed);
  } catch (const CLI::Success&) {
    return Outcome::kHelp;
  } catch (const CLI::ArgumentMismatch& error) {
    return absl::InvalidArgumentError(MissingValueMessage(error.what()));
  } catch (const CLI::ParseError& error) {
    return absl::InvalidArgumentError(error.what());
  }
  for (const std::string& extra : app_->remaining(/*recurse=*/true)) {
    if (extra == "--") continue;
    if (extra.size() > 1 && extra[0] == '-') {
      return absl::InvalidArgumentError(absl::StrCat("unknown flag ", extra));
    }
    if (command() == nullptr && !app_->get_subcommands({}).empty()) {
      return absl::InvalidArgumentError(absl::StrCat("unknown command \"", extra, "\""));
    }
    return absl::InvalidArgumentError(absl::StrCat("unexpected argument \"", extra, "\""));
  }
  for (const auto& [option, variable] : fallbacks_) {
    if (option->count() > 0) continue;
    const std::optional<std::string> value = getenv(variable);
    if (!value.has_value() || value->empty()) continue;
    try {
      option->add_result(*value);
      option->run_callback();
    } catch (const CLI::Error& error) {
      return absl::InvalidArgumentError(MessageFrom(error, *option, variable));
    }
  }
  return Outcome::kRun;
}

std::optional<int> CommandLine::ParseMain(int argc, const char* const* argv) {
  absl::StatusOr<Outcome> outcome = Parse(argc, argv);
  if (!outcome.ok()) {
    std::fputs(UsageError(outcome.status().message()).c_str(), stderr);
    return 2;
  }
  if (*outcome == Outcome::kHelp) {
    std::fputs(Help().c_str(), stdout);
    return 0;
  }
  return std::nullopt;
}

CLI::App* CommandLine::command() const {
  const std::vector<CLI::App*> parsed = app_->get_subcommands();
  return parsed.empty() ? nullptr : parsed.front();
}

std::string CommandLine::Help() const {
  const CLI::App* shown = command() != nullptr ? command() : app_.get();
  return FormatHelp(*shown, *annotations_);
}

const std::string& CommandLine::Usage(const CLI::App& app) const {
  return annotations_->usage.at(&app);
}

std::string CommandLine::UsageError(absl::string_view message) const {
  const std::string& usage = annotations_->usage.at(app_.get());
  std::string program = usage.substr(0, usage.find(' '));
  if (command() != nullptr) absl::StrAppend(&program, " ", command()->get_name());
  const CLI::App& shown = command() != nullptr ? *command() : *app_;
  return absl::StrCat(program, ": ", message, "\nUsage: ", Usage(shown), "\nRun '", program,
                      " --help' for details.\n");
}

CLI::Option* AddText(CLI::App& app, const std::string& names, std::string* value,
                     const std::string& value_name, const std::string& help) {
  return app.add_option(names, *value, help)->type_name(value_name)->capture_default_str();
}

CLI::Option* AddTexts(CLI::App& app, const std::string& names, std::vector<std::string>* values,
                      const std::string& value_name, const std::string& help) {
  return app.add_option(names, *values, help)
      ->type_name(value_name)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->description(absl::StrCat(help, " (repeatable)"));
}

CLI::Option* AddInteger(CLI::App& app, const std::string& names, std::int64_t* value,
                        std::int64_t min, std::int64_t max, const std::string& value_name,
                        const std::string& help) {
  return AddIntegerOf(app, names, value, min, max, value_name, help);
}

CLI::Option* AddInteger(CLI::App& app, const std::string& names, int* value, int min, int max,
                        const std::string& value_name, const std::string& help) {
  return AddIntegerOf(app, names, value, min, max, value_name, help);
}

CLI::Option* AddInteger(CLI::App& app, const std::string& names, std::uint64_t* value,
                        std::uint64_t min, std::uint64_t max, const std::string& value_name,
                        const std::string& help) {
  return AddIntegerOf(app, names, value, min, max, value_name, help);
}

CLI::Option* AddNumber(CLI::App& app, const std::string& names, double* value, double min,
                       double max, const std::string& value_name, const std::string& help) {
  return AddChecked(app, names, value, value_name, help, [min, max](std::string& text) {
    double parsed;
    if (absl::SimpleAtod(text, &parsed) && std::isfinite(parsed) && parsed >= min &&
        parsed <= max) {
      return std::string();
    }
    return absl::StrFormat("expected a number from %g to %g, got \"%s\"", min, max, text);
  });
}

CLI::Option* AddSwitch(CLI::App& app, const std::string& names, bool* value,
                       const std::string& help) {
  return app.add_flag(names, *value, help)->capture_default_str();
}

CLI::Option* AddOnOff(CLI::App& app, const std::string& names, bool* value,
                      const std::string& help) {
  return AddChecked(app, names, value, "on|off", help,
                    [](std::string& text) {
                      if (text == "on" || text == "true" || text == "1") {
                        text = "true";
                      } else if (text == "off" || text == "false" || text == "0") {
                        text = "false";
                      } else {
                        return absl::StrCat("expected on or off, got \"", text, "\"");
                      }
                      return std::string();
                    })
      ->default_str(*value ? "on" : "off");
}

CLI::Option* AddChoice(CLI::App& app, const std::string& names, std::string* value,
                       std::span<const OptionName> choices, const std::string& value_name,
                       const std::string& help) {
  std::vector<std::pair<std::string, std::string>> table;
  std::vector<std::string> old_names;
  for (const OptionName& choice : choices) {
    table.emplace_back(choice.name, choice.old_name);
    if (!choice.old_name.empty()) {
      old_names.push_back(
          absl::StrCat(std::string(choice.old_name), " for ", std::string(choice.name)));
    }
  }
  const std::string list = OptionNameList(choices);
  std::string description = absl::StrCat(help, ": ", list);
  if (!old_names.empty()) {
    absl::StrAppend(&description, "; old names still accepted: ", absl::StrJoin(old_names, ", "));
  }
  return AddChecked(app, names, value, value_name, description,
                    [table = std::move(table), list](std::string& text) {
                      for (const auto& [name, old_name] : table) {
                        if (text == name || (!old_name.empty() && text == old_name)) {
                          text = name;
                          return std::string();
                        }
                      }
                      return absl::StrCat("expected ", list, ", got \"", text, "\"");
                    });
}

CLI::Option* AddPositional(CLI::App& app, const std::string& value_name, std::string* value,
                           const std::string& help) {
  return app.add_option(value_name, *value, help)->type_name(value_name);
}

}  // namespace motionq
