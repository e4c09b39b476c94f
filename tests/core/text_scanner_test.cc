#include "core/internal/text_scanner.h"

#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace motionq::internal {
namespace {

std::vector<std::string> Tokens(std::string_view line) {
  std::vector<std::string> tokens;
  TokenScanner scanner(line);
  for (std::string_view token = scanner.NextToken(); !token.empty(); token = scanner.NextToken()) {
    tokens.emplace_back(token);
  }
  return tokens;
}

TEST(TextScannerTest, SeparatorsAndComments) {
  EXPECT_EQ(Tokens("  limits (-160.0, 20.0)\r"),
            (std::vector<std::string>{"limits", "-160.0", "20.0"}));
  EXPECT_EQ(Tokens("dof rx ry # rz"), (std::vector<std::string>{"dof", "rx", "ry"}));
  EXPECT_EQ(Tokens("\t\v\f"), std::vector<std::string>{});
}

TEST(TextScannerTest, NextDoubleParsesNumbersAndNamesTheBadToken) {
  TokenScanner scanner("1.5 -2e3 +0.25 .5 12abc nan 1e999");
  double value = 0;
  std::string_view token;
  ASSERT_EQ(scanner.NextDouble(&value), NumberError::kOk);
  EXPECT_EQ(value, 1.5);
  ASSERT_EQ(scanner.NextDouble(&value), NumberError::kOk);
  EXPECT_EQ(value, -2000);
  ASSERT_EQ(scanner.NextDouble(&value), NumberError::kOk);
  EXPECT_EQ(value, 0.25);
  ASSERT_EQ(scanner.NextDouble(&value), NumberError::kOk);
  EXPECT_EQ(value, 0.5);
  EXPECT_EQ(scanner.NextDouble(&value, &token), NumberError::kUnparsable);
  EXPECT_EQ(token, "12abc");
  EXPECT_EQ(scanner.NextDouble(&value, &token), NumberError::kNotFinite);
  EXPECT_EQ(token, "nan");
  EXPECT_EQ(scanner.NextDouble(&value, &token), NumberError::kNotFinite);
  EXPECT_EQ(token, "1e999");
  EXPECT_EQ(scanner.NextDouble(&value, &token), NumberError::kMissing);
}

// NextDouble has its own path for short decimals; it must agree with std::from_chars bit for
// bit, including where that path hands over (19 digits, 2^53, exponents beyond +-22).
TEST(TextScannerTest, NextDoubleAgreesWithFromChars) {
  std::mt19937_64 random(2026);
  std::uniform_int_distribution<int> digit_count(1, 21), digit(0, 9), exponent(-40, 40),
      shape(0, 5);
  for (int i = 0; i < 200000; ++i) {
    std::string text;
    if (shape(random) == 0) text += '-';
    const int digits = digit_count(random);
    const int point = std::uniform_int_distribution<int>(0, digits)(random);
    for (int d = 0; d < digits; ++d) {
      if (d == point && shape(random) < 4) text += '.';
      text += static_cast<char>('0' + digit(random));
    }
    if (shape(random) < 2)
      text += (shape(random) < 3 ? "e" : "E") + std::to_string(exponent(random));
    double expected = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), expected);
    ASSERT_EQ(ec, std::errc()) << text;
    ASSERT_EQ(end, text.data() + text.size()) << text;
    double value = 0;
    const std::string line = text + " ";
    TokenScanner scanner(line);
    ASSERT_EQ(scanner.NextDouble(&value), NumberError::kOk) << text;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(value), std::bit_cast<std::uint64_t>(expected))
        << text << ": " << value << " vs " << expected;
  }
}

TEST(TextScannerTest, ParseFiniteDoubleWantsTheWholeToken) {
  double value = 0;
  EXPECT_EQ(ParseFiniteDouble("0.45", &value), NumberError::kOk);
  EXPECT_EQ(value, 0.45);
  EXPECT_EQ(ParseFiniteDouble("0.45 1", &value), NumberError::kUnparsable);
  EXPECT_EQ(ParseFiniteDouble("+-1", &value), NumberError::kUnparsable);
  EXPECT_EQ(ParseFiniteDouble("inf", &value), NumberError::kNotFinite);
  EXPECT_EQ(ParseFiniteDouble("", &value), NumberError::kMissing);
}

TEST(TextScannerTest, ParseInt) {
  EXPECT_EQ(ParseInt("42"), 42);
  EXPECT_EQ(ParseInt("+7"), 7);
  EXPECT_EQ(ParseInt("-3"), -3);
  EXPECT_EQ(ParseInt("4.0"), std::nullopt);
  EXPECT_EQ(ParseInt(""), std::nullopt);
  EXPECT_EQ(ParseInt("99999999999999999999"), std::nullopt);
}

TEST(TextScannerTest, FindBinaryByteAllowsTabsAndLineEnds) {
  EXPECT_EQ(FindBinaryByte("a\tb\r\n"), std::string_view::npos);
  EXPECT_EQ(FindBinaryByte("caf\xc3\xa9"), std::string_view::npos);
  EXPECT_EQ(FindBinaryByte(std::string_view("ab\0c", 4)), 2u);
  EXPECT_EQ(FindBinaryByte("x\x7f"), 1u);
}

TEST(TextScannerTest, QuoteEscapesAndShortens) {
  EXPECT_EQ(Quote("lfemur"), "'lfemur'");
  EXPECT_EQ(Quote(std::string_view("a\0", 2)), "'a\\x00'");
  EXPECT_EQ(Quote(std::string(100, 'x')), "'" + std::string(40, 'x') + "...'");
}

TEST(TextScannerTest, CaseAndBlanks) {
  EXPECT_TRUE(EqualsIgnoreCase("LFemur", "lfemur"));
  EXPECT_FALSE(EqualsIgnoreCase("lfemur", "lfemu"));
  EXPECT_EQ(AsciiLower("ROOT"), "root");
  EXPECT_EQ(StripBlanks(" \t x y \r"), "x y");
}

}  // namespace
}  // namespace motionq::internal
