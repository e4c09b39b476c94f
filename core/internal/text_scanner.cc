#include "core/internal/text_scanner.h"

#include "absl/strings/ascii.h"
#include "absl/strings/escaping.h"

namespace motionq::internal {

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (absl::ascii_tolower(static_cast<unsigned char>(a[i])) !=
        absl::ascii_tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

std::string AsciiLower(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = absl::ascii_tolower(static_cast<unsigned char>(c));
  return lower;
}

std::string_view StripBlanks(std::string_view text) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  return text;
}

std::size_t FindBinaryByte(std::string_view text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (ClassOf(text[i]) == CharClass::kBinary) return i;
  }
  return std::string_view::npos;
}

std::string Quote(std::string_view token) {
  constexpr std::size_t kMaxShown = 40;
  if (token.size() <= kMaxShown) return StrCat("'", absl::CHexEscape(ToAbsl(token)), "'");
  return StrCat("'", absl::CHexEscape(ToAbsl(token.substr(0, kMaxShown))), "...'");
}

std::string DescribeNumberError(NumberError error, std::string_view token) {
  switch (error) {
    case NumberError::kOk:
      return "no error";
    case NumberError::kMissing:
      return "expected a number, got end of line";
    case NumberError::kUnparsable:
      return StrCat("expected a number, got ", Quote(token));
    case NumberError::kNotFinite:
      return StrCat("expected a finite number, got ", Quote(token));
  }
  return "unknown number error";
}

NumberError ParseFiniteDouble(std::string_view token, double* value) {
  TokenScanner scanner(token);
  std::string_view bad;
  NumberError error = scanner.NextDouble(value, &bad);
  if (error != NumberError::kOk) return error;
  // The token must be a single number, with nothing but separators around it.
  return scanner.HasToken() ? NumberError::kUnparsable : NumberError::kOk;
}

std::optional<std::int64_t> ParseInt(std::string_view token) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  std::int64_t value = 0;
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || first == last) return std::nullopt;
  return value;
}

}  // namespace motionq::internal
