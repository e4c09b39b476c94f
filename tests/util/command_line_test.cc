#include "util/command_line.h"

#include <gtest/gtest.h>

#include <map>

namespace motionq {
namespace {

using Env = std::map<std::string, std::string>;

Getenv From(const Env& env) {
  return [env](const std::string& name) -> std::optional<std::string> {
    auto it = env.find(name);
    if (it == env.end()) return std::nullopt;
    return it->second;
  };
}

// Every kind of flag on one command line, bound to its own variables.
struct Flags {
  std::string text = "start";
  std::vector<std::string> tags;
  int count = 16;
  double rate = 120;
  bool json = false;
  bool keep = true;
  std::string metric = "chi-square";
  std::string first;
  CommandLine line{"prog [options]", "Does things."};

  Flags() {
    FallBackOn(AddText(line.app(), "--text", &text, "TEXT", "some text"), "PROG_TEXT");
    AddTexts(line.app(), "--tag", &tags, "K=V", "a tag");
    FallBackOn(AddInteger(line.app(), "-n,--rerank-candidates,--rerank_candidates", &count, 0, 1000,
                          "N", "how many"),
               "PROG_COUNT");
    AddNumber(line.app(), "--rate", &rate, 1, 10000, "FPS", "frame rate");
    AddSwitch(line.app(), "--json", &json, "print JSON");
    FallBackOn(AddOnOff(line.app(), "--keep", &keep, "keep things"), "PROG_KEEP");
    AddChoice(line.app(), "--metric", &metric, kMetricNames, "NAME", "distance");
    AddPositional(line.app(), "FIRST", &first, "the first argument");
  }
  void FallBackOn(CLI::Option* option, const std::string& variable) {
    line.FallBackOn(option, variable);
  }
};

TEST(CommandLineTest, ParsesEveryKindOfFlagInBothForms) {
  Flags flags;
  auto outcome =
      flags.line.Parse({"--text", "hello", "--tag=a=1", "--tag", "b=2", "-n", "7", "--rate=60",
                        "--json", "--keep", "off", "--metric", "l2", "positional"});
  ASSERT_TRUE(outcome.ok()) << outcome.status();
  EXPECT_EQ(*outcome, CommandLine::Outcome::kRun);
  EXPECT_EQ(flags.text, "hello");
  EXPECT_EQ(flags.tags, (std::vector<std::string>{"a=1", "b=2"}));
  EXPECT_EQ(flags.count, 7);
  EXPECT_EQ(flags.rate, 60);
  EXPECT_TRUE(flags.json);
  EXPECT_FALSE(flags.keep);
  EXPECT_EQ(flags.metric, "l2");
  EXPECT_EQ(flags.first, "positional");
}

TEST(CommandLineTest, DefaultsStayWhenNothingIsGiven) {
  Flags flags;
  ASSERT_TRUE(flags.line.Parse({}).ok());
  EXPECT_EQ(flags.text, "start");
  EXPECT_EQ(flags.count, 16);
  EXPECT_TRUE(flags.keep);
  EXPECT_FALSE(flags.json);
}

TEST(CommandLineTest, OldSpellingsOfFlagsAndValuesAreAccepted) {
  Flags flags;
  ASSERT_TRUE(flags.line.Parse({"--rerank_candidates", "3", "--metric", "chi2"}).ok());
  EXPECT_EQ(flags.count, 3);
  EXPECT_EQ(flags.metric, "chi-square");  // stored under its current name
}

TEST(CommandLineTest, ASwitchTakesAnExplicitValueAndTheLastValueWins) {
  Flags flags;
  ASSERT_TRUE(flags.line.Parse({"--json", "--json=false", "-n", "1", "-n", "2"}).ok());
  EXPECT_FALSE(flags.json);
  EXPECT_EQ(flags.count, 2);
}

TEST(CommandLineTest, EnvironmentFillsWhatTheCommandLineLeavesOut) {
  Flags flags;
  ASSERT_TRUE(
      flags.line
          .Parse({"-n", "9"},
                 From({{"PROG_TEXT", "from env"}, {"PROG_COUNT", "5"}, {"PROG_KEEP", "off"}}))
          .ok());
  EXPECT_EQ(flags.text, "from env");
  EXPECT_EQ(flags.count, 9);  // the flag wins over its variable
  EXPECT_FALSE(flags.keep);
}

std::string ErrorOf(const std::vector<std::string>& args, const Env& env = {}) {
  Flags flags;
  absl::StatusOr<CommandLine::Outcome> outcome = flags.line.Parse(args, From(env));
  EXPECT_FALSE(outcome.ok()) << "parsed: " << testing::PrintToString(args);
  if (outcome.ok()) return "";
  EXPECT_TRUE(absl::IsInvalidArgument(outcome.status()));
  return std::string(outcome.status().message());
}

TEST(CommandLineTest, BadInputIsInvalidArgumentNamingTheFlagOrVariable) {
  EXPECT_EQ(ErrorOf({"-n", "x7"}),
            "--rerank-candidates: expected an integer from 0 to 1000, got \"x7\"");
  EXPECT_EQ(ErrorOf({"-n", "1001"}),
            "--rerank-candidates: expected an integer from 0 to 1000, got \"1001\"");
  EXPECT_EQ(ErrorOf({"--rate", "fast"}), "--rate: expected a number from 1 to 10000, got \"fast\"");
  EXPECT_EQ(ErrorOf({"--rate", "inf"}), "--rate: expected a number from 1 to 10000, got \"inf\"");
  EXPECT_EQ(ErrorOf({"--keep", "maybe"}), "--keep: expected on or off, got \"maybe\"");
  EXPECT_EQ(ErrorOf({"--metric", "cosine"}),
            "--metric: expected l1, l2, chi-square or intersection, got \"cosine\"");
  EXPECT_EQ(ErrorOf({"--bogus"}), "unknown flag --bogus");
  EXPECT_EQ(ErrorOf({"one", "two"}), "unexpected argument \"two\"");
  EXPECT_EQ(ErrorOf({"--text"}), "--text needs a value (TEXT)");
  EXPECT_EQ(ErrorOf({}, {{"PROG_COUNT", "many"}}),
            "PROG_COUNT: expected an integer from 0 to 1000, got \"many\"");
  EXPECT_EQ(ErrorOf({}, {{"PROG_KEEP", "maybe"}}), "PROG_KEEP: expected on or off, got \"maybe\"");
}

TEST(CommandLineTest, HelpListsEveryFlagWithDefaultsVariablesAndOldSpellings) {
  Flags flags;
  absl::StatusOr<CommandLine::Outcome> outcome = flags.line.Parse({"--json", "--help"});
  ASSERT_TRUE(outcome.ok()) << outcome.status();
  EXPECT_EQ(*outcome, CommandLine::Outcome::kHelp);
  // The name column is as wide as the widest name plus two spaces; help wraps at 100 columns.
  EXPECT_EQ(flags.line.Help(),
            "Usage: prog [options]\n"
            "\n"
            "Does things.\n"
            "\n"
            "Options:\n"
            "  -h, --help                 show this help and exit\n"
            "      --text TEXT            some text (default: start; environment: PROG_TEXT)\n"
            "      --tag K=V              a tag (repeatable)\n"
            "  -n, --rerank-candidates N  how many (default: 16; environment: PROG_COUNT; old "
            "spelling\n"
            "                             --rerank_candidates still accepted)\n"
            "      --rate FPS             frame rate (default: 120)\n"
            "      --json                 print JSON\n"
            "      --keep on|off          keep things (default: on; environment: PROG_KEEP)\n"
            "      --metric NAME          distance: l1, l2, chi-square or intersection; old names "
            "still accepted:\n"
            "                             chi2 for chi-square (default: chi-square)\n");
}

TEST(CommandLineTest, SubcommandsTakeTheTopLevelFlagsBeforeOrAfterTheirName) {
  CommandLine line("tool [global options] COMMAND [options]", "A tool.");
  std::string server = "default";
  AddText(line.app(), "--server", &server, "HOST:PORT", "where");
  CLI::App& get = line.AddCommand("get", "show one", "tool get ID", "Shows one.");
  std::string id;
  AddPositional(get, "ID", &id, "which")->required();
  CLI::App& list = line.AddCommand("list", "list all", "tool list", "Lists.");
  int limit = 100;
  AddInteger(list, "--limit", &limit, 0, 1000, "N", "at most");

  ASSERT_TRUE(line.Parse({"get", "7", "--server", "s:1"}).ok());
  EXPECT_EQ(line.command(), &get);
  EXPECT_EQ(id, "7");
  EXPECT_EQ(server, "s:1");
  EXPECT_EQ(line.Usage(*line.command()), "tool get ID");
}

TEST(CommandLineTest, SubcommandErrorsAndHelp) {
  const auto parse = [](const std::vector<std::string>& args) {
    CommandLine line("tool COMMAND", "A tool.");
    std::string server;
    AddText(line.app(), "--server", &server, "HOST:PORT", "where");
    CLI::App& get = line.AddCommand("get", "show one", "tool get ID", "Shows one.");
    std::string id;
    AddPositional(get, "ID", &id, "which")->required();
    absl::StatusOr<CommandLine::Outcome> outcome = line.Parse(args);
    return std::make_pair(outcome.ok() ? std::string(line.Help()) : std::string(),
                          outcome.status());
  };
  EXPECT_EQ(parse({"nope"}).second.message(), "unknown command \"nope\"");
  EXPECT_FALSE(parse({"get"}).second.ok());  // ID is required
  EXPECT_EQ(parse({"get", "1", "2"}).second.message(), "unexpected argument \"2\"");
  EXPECT_EQ(parse({"get", "--help"}).first,
            "Usage: tool get ID\n"
            "\n"
            "Shows one.\n"
            "\n"
            "Options:\n"
            "  -h, --help              show this help and exit\n"
            "\n"
            "Global options:\n"
            "      --server HOST:PORT  where\n");
  EXPECT_EQ(parse({"--help"}).first,
            "Usage: tool COMMAND\n"
            "\n"
            "A tool.\n"
            "\n"
            "Commands:\n"
            "  get  show one\n"
            "\n"
            "Global options (before or after the command):\n"
            "  -h, --help              show this help and exit\n"
            "      --server HOST:PORT  where\n");
}

}  // namespace
}  // namespace motionq
