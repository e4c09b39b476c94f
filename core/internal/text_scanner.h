// Tokenizing and number parsing for the line-oriented Acclaim text formats (ASF, AMC) and other
// small text inputs such as the labels TSV.
//
// Everything here works on std::string_view over caller-owned memory and never allocates on the
// success path. Separators are blanks, tabs, CR, commas and parentheses, so "(-160.0, 20.0)"
// reads as two numbers. '#' starts a comment that runs to the end of the line. Thread-safe: no
// shared state beyond constant tables.
#ifndef MOTIONQ_CORE_INTERNAL_TEXT_SCANNER_H_
#define MOTIONQ_CORE_INTERNAL_TEXT_SCANNER_H_

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace motionq::internal {

// Debian's abseil is built with its own absl::string_view, to which std::string_view does not
// convert. These helpers take std::string_view so callers need no conversions.
inline absl::string_view ToAbsl(std::string_view text) { return {text.data(), text.size()}; }

template <typename T>
decltype(auto) ToStrCatArg(const T& value) {
  if constexpr (std::is_same_v<T, std::string_view>) {
    return ToAbsl(value);
  } else {
    return (value);
  }
}

// absl::StrCat that also accepts std::string_view arguments.
template <typename... Args>
std::string StrCat(const Args&... args) {
  return absl::StrCat(ToStrCatArg(args)...);
}

// ASCII case-insensitive equality.
bool EqualsIgnoreCase(std::string_view a, std::string_view b);

// ASCII lower-case copy.
std::string AsciiLower(std::string_view text);

// `text` without leading and trailing blanks, tabs, CR, VT and FF.
std::string_view StripBlanks(std::string_view text);

enum class CharClass : std::uint8_t {
  kText,       // part of a token
  kSeparator,  // blank, tab, CR, VT, FF, ',', '(', ')'
  kComment,    // '#'
  kBinary,     // NUL, other C0 control bytes, DEL: never part of a text file
};

namespace text_scanner_detail {
constexpr std::array<CharClass, 256> MakeCharClassTable() {
  std::array<CharClass, 256> table{};
  for (int c = 0; c < 0x20; ++c) table[c] = CharClass::kBinary;
  table[0x7f] = CharClass::kBinary;
  for (unsigned char c : {' ', '\t', '\r', '\v', '\f', ',', '(', ')'}) {
    table[c] = CharClass::kSeparator;
  }
  table['#'] = CharClass::kComment;
  // '\n' only reaches a scanner when a caller passes several lines; treat it as a blank.
  table['\n'] = CharClass::kSeparator;
  return table;
}
inline constexpr std::array<CharClass, 256> kCharClass = MakeCharClassTable();
}  // namespace text_scanner_detail

inline CharClass ClassOf(char c) {
  return text_scanner_detail::kCharClass[static_cast<unsigned char>(c)];
}

// Offset of the first byte that cannot occur in a text file (see CharClass::kBinary; LF and tab
// are text), or std::string_view::npos.
std::size_t FindBinaryByte(std::string_view text);

// `line` without one trailing CR (for CRLF files).
inline std::string_view StripCarriageReturn(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

// A short, printable rendering of `token` for error messages: quoted, C-escaped, cut to
// 40 bytes.
std::string Quote(std::string_view token);

// Why a token is not a usable number.
enum class NumberError : std::uint8_t {
  kOk,
  kMissing,     // end of line (or comment) where a number was expected
  kUnparsable,  // not a decimal number, or trailing junk such as "1.5x"
  kNotFinite,   // NaN, infinity, or outside the range of double
};

// "expected a number, got 'abc'" and similar, for `error` on `token`.
std::string DescribeNumberError(NumberError error, std::string_view token);

// Parses all of `token` (an optional sign, then decimal or scientific notation) as a finite
// double.
NumberError ParseFiniteDouble(std::string_view token, double* value);

// Parses all of `token` as a decimal integer with an optional sign.
std::optional<std::int64_t> ParseInt(std::string_view token);

// Walks the tokens of one line. Reaching a '#' ends the line.
class TokenScanner {
 public:
  explicit TokenScanner(std::string_view line)
      : pos_(line.data()), end_(line.data() + line.size()) {}

  // Skips separators; true if a token follows (not end of line, not a comment).
  bool HasToken() {
    while (pos_ != end_ && ClassOf(*pos_) == CharClass::kSeparator) ++pos_;
    return pos_ != end_ && *pos_ != '#';
  }

  // The next token, or an empty view at the end of the line.
  std::string_view NextToken() {
    if (!HasToken()) return {};
    const char* start = pos_;
    while (pos_ != end_ && ClassOf(*pos_) == CharClass::kText) ++pos_;
    if (pos_ == start) ++pos_;  // a lone binary byte is a token of its own
    return {start, static_cast<std::size_t>(pos_ - start)};
  }

  // Parses the next token as a finite double. On error `*token` (if given) receives the
  // offending token and the scanner moves past it. The result is always the correctly rounded
  // value that std::from_chars gives; short decimals (the usual case) take a faster path.
  NumberError NextDouble(double* value, std::string_view* token = nullptr) {
    if (!HasToken()) {
      if (token != nullptr) *token = {};
      return NumberError::kMissing;
    }
    if (ParseShortDecimal(value)) return NumberError::kOk;
    const char* start = pos_;
    const char* first = pos_;
    if (*first == '+' && first + 1 != end_ && (IsDigit(first[1]) || first[1] == '.')) ++first;
    auto [ptr, ec] = std::from_chars(first, end_, *value);
    if (ec == std::errc() && (ptr == end_ || ClassOf(*ptr) == CharClass::kSeparator ||
                              ClassOf(*ptr) == CharClass::kComment)) {
      pos_ = ptr;
      if (std::isfinite(*value)) return NumberError::kOk;
      if (token != nullptr) *token = {start, static_cast<std::size_t>(ptr - start)};
      return NumberError::kNotFinite;
    }
    pos_ = start;
    std::string_view bad = NextToken();
    if (token != nullptr) *token = bad;
    return ec == std::errc::result_out_of_range &&
                   bad.size() == static_cast<std::size_t>(ptr - start)
               ? NumberError::kNotFinite
               : NumberError::kUnparsable;
  }

  // Number of tokens left on the line; consumes them.
  int CountRemainingTokens() {
    int count = 0;
    while (!NextToken().empty()) ++count;
    return count;
  }

  // The unscanned remainder of the line.
  std::string_view rest() const { return {pos_, static_cast<std::size_t>(end_ - pos_)}; }

 private:
  static bool IsDigit(char c) { return static_cast<unsigned char>(c - '0') < 10; }

  // Clinger's fast path: a decimal with at most 19 digits whose value is m * 10^e with
  // m <= 2^53 and |e| <= 22 is one exactly rounded multiplication or division of two exact
  // doubles. Returns false, consuming nothing, for anything else.
  bool ParseShortDecimal(double* value) {
    static constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                              1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                              1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const char* p = pos_;
    const bool negative = *p == '-';
    if (*p == '-' || *p == '+') ++p;
    std::uint64_t mantissa = 0;
    int digits = 0;
    int exponent = 0;
    for (; p != end_ && IsDigit(*p); ++p, ++digits) mantissa = mantissa * 10 + (*p - '0');
    if (p != end_ && *p == '.') {
      const char* fraction = ++p;
      for (; p != end_ && IsDigit(*p); ++p, ++digits) mantissa = mantissa * 10 + (*p - '0');
      exponent = -static_cast<int>(p - fraction);
    }
    if (digits == 0 || digits > 19) return false;
    if (p != end_ && (*p == 'e' || *p == 'E')) {
      ++p;
      const bool negative_exponent = p != end_ && *p == '-';
      if (p != end_ && (*p == '-' || *p == '+')) ++p;
      if (p == end_ || !IsDigit(*p)) return false;
      int written = 0;
      for (; p != end_ && IsDigit(*p); ++p) {
        if (written < 1000) written = written * 10 + (*p - '0');
      }
      exponent += negative_exponent ? -written : written;
    }
    if (p != end_ && ClassOf(*p) != CharClass::kSeparator && ClassOf(*p) != CharClass::kComment) {
      return false;
    }
    if (mantissa > (std::uint64_t{1} << 53) || exponent < -22 || exponent > 22) return false;
    double magnitude = static_cast<double>(mantissa);
    magnitude =
        exponent < 0 ? magnitude / kPowersOfTen[-exponent] : magnitude * kPowersOfTen[exponent];
    *value = negative ? -magnitude : magnitude;
    pos_ = p;
    return true;
  }

  const char* pos_;
  const char* end_;
};

}  // namespace motionq::internal

#endif  // MOTIONQ_CORE_INTERNAL_TEXT_SCANNER_H_
