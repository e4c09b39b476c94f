#include "client/cli/flags.h"

#include <gtest/gtest.h>

namespace motionq::cli {
namespace {

const std::vector<FlagSpec> kSpecs = {
    {"id", '\0', "ID", "clip"},
    {"top-k", 'k', "N", "hits"},
    {"json", '\0', "", "json"},
    {"tag", '\0', "K=V", "tag", /*repeated=*/true},
};

TEST(FlagsTest, ParsesValuesSwitchesAliasesRepeatsAndPositionals) {
  absl::StatusOr<ParsedArgs> args = ParseFlags(
      kSpecs, {"pos1", "--id", "7", "-k", "3", "--json", "--tag=a=b", "--tag", "c=", "pos2"});
  ASSERT_TRUE(args.ok()) << args.status();
  EXPECT_EQ(args->Get("id"), "7");
  EXPECT_EQ(args->Get("top-k"), "3");
  EXPECT_TRUE(args->Has("json"));
  EXPECT_FALSE(args->Has("absent"));
  EXPECT_EQ(args->Get("absent", "fallback"), "fallback");
  EXPECT_EQ(args->GetAll("tag"), (std::vector<std::string>{"a=b", "c="}));
  EXPECT_EQ(args->positionals(), (std::vector<std::string>{"pos1", "pos2"}));
  EXPECT_EQ(*args->GetInt("id", 0, 1, 10), 7);
  EXPECT_EQ(*args->GetInt("absent", 5, 1, 10), 5);
}

TEST(FlagsTest, DoubleDashEndsFlagsAndADashAloneIsPositional) {
  absl::StatusOr<ParsedArgs> args = ParseFlags(kSpecs, {"-", "--", "--json", "-k"});
  ASSERT_TRUE(args.ok());
  EXPECT_FALSE(args->Has("json"));
  EXPECT_EQ(args->positionals(), (std::vector<std::string>{"-", "--json", "-k"}));
}

TEST(FlagsTest, RejectsUnknownMissingDuplicateAndMalformedArguments) {
  const auto message = [](const std::vector<std::string>& argv) {
    absl::StatusOr<ParsedArgs> args = ParseFlags(kSpecs, argv);
    EXPECT_FALSE(args.ok());
    EXPECT_TRUE(absl::IsInvalidArgument(args.status()));
    return std::string(args.status().message());
  };
  EXPECT_EQ(message({"--bogus"}), "unknown flag --bogus");
  EXPECT_EQ(message({"-x"}), "unknown flag -x");
  EXPECT_EQ(message({"--id"}), "--id needs a value (ID)");
  EXPECT_EQ(message({"--id", "1", "--id", "2"}), "--id given twice");
  EXPECT_EQ(message({"--json=yes"}), "--json takes no value");

  absl::StatusOr<ParsedArgs> args = ParseFlags(kSpecs, {"--id", "x7", "-k", "0"});
  ASSERT_TRUE(args.ok());
  EXPECT_EQ(args->GetInt("id", 0, 1, 10).status().message(),
            "--id: expected an integer from 1 to 10, got \"x7\"");
  EXPECT_FALSE(args->GetInt("top-k", 0, 1, 10).ok());
  EXPECT_FALSE(ParseInt("99999999999999999999", "n", 0, INT64_MAX).ok());
}

TEST(FlagsTest, HelpListsEveryFlagAligned) {
  EXPECT_EQ(FlagHelp(kSpecs),
            "      --id ID    clip\n"
            "  -k, --top-k N  hits\n"
            "      --json     json\n"
            "      --tag K=V  tag (repeatable)\n");
}

}  // namespace
}  // namespace motionq::cli
