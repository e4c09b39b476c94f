#include "client/cli/flags.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace motionq::cli {

std::string ParsedArgs::Get(absl::string_view name, absl::string_view fallback) const {
  auto it = values_.find(std::string(name));
  return it == values_.end() ? std::string(fallback) : it->second.back();
}

std::vector<std::string> ParsedArgs::GetAll(absl::string_view name) const {
  auto it = values_.find(std::string(name));
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

absl::StatusOr<int64_t> ParsedArgs::GetInt(absl::string_view name, int64_t fallback, int64_t min,
                                           int64_t max) const {
  if (!Has(name)) return fallback;
  return ParseInt(Get(name), absl::StrCat("--", name), min, max);
}

absl::StatusOr<double> ParsedArgs::GetDouble(absl::string_view name, double fallback, double min,
                                             double max) const {
  if (!Has(name)) return fallback;
  const std::string text = Get(name);
  double value;
  if (!absl::SimpleAtod(text, &value) || !std::isfinite(value) || value < min || value > max) {
    return absl::InvalidArgumentError(
        absl::StrFormat("--%s: expected a number from %g to %g, got \"%s\"", name, min, max, text));
  }
  return value;
}

absl::StatusOr<int64_t> ParseInt(absl::string_view text, absl::string_view what, int64_t min,
                                 int64_t max) {
  int64_t value;
  if (!absl::SimpleAtoi(text, &value) || value < min || value > max) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: expected an integer from %d to %d, got \"%s\"", what, min, max, text));
  }
  return value;
}

absl::StatusOr<ParsedArgs> ParseFlags(const std::vector<FlagSpec>& specs,
                                      const std::vector<std::string>& args) {
  ParsedArgs parsed;
  bool flags_ended = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (flags_ended || arg.size() < 2 || arg[0] != '-') {
      parsed.AddPositional(arg);
      continue;
    }
    if (arg == "--") {
      flags_ended = true;
      continue;
    }
    std::string name;
    std::string inline_value;
    bool has_inline_value = false;
    const FlagSpec* spec = nullptr;
    if (arg[1] == '-') {
      name = arg.substr(2);
      if (const auto eq = name.find('='); eq != std::string::npos) {
        inline_value = name.substr(eq + 1);
        has_inline_value = true;
        name.resize(eq);
      }
      auto it = std::find_if(specs.begin(), specs.end(),
                             [&](const FlagSpec& s) { return s.name == name; });
      if (it != specs.end()) spec = &*it;
    } else if (arg.size() == 2) {
      auto it = std::find_if(specs.begin(), specs.end(),
                             [&](const FlagSpec& s) { return s.short_name == arg[1]; });
      if (it != specs.end()) spec = &*it;
    }
    if (spec == nullptr) return absl::InvalidArgumentError(absl::StrCat("unknown flag ", arg));
    if (spec->value_name.empty()) {
      if (has_inline_value) {
        return absl::InvalidArgumentError(absl::StrCat("--", spec->name, " takes no value"));
      }
      parsed.Add(spec->name, "true");
      continue;
    }
    if (!has_inline_value) {
      if (i + 1 >= args.size()) {
        return absl::InvalidArgumentError(
            absl::StrCat(arg, " needs a value (", spec->value_name, ")"));
      }
      inline_value = args[++i];
    }
    if (!spec->repeated && parsed.Has(spec->name)) {
      return absl::InvalidArgumentError(absl::StrCat("--", spec->name, " given twice"));
    }
    parsed.Add(spec->name, std::move(inline_value));
  }
  return parsed;
}

std::string FlagHelp(const std::vector<FlagSpec>& specs) {
  std::vector<std::string> left;
  std::size_t width = 0;
  for (const FlagSpec& spec : specs) {
    std::string text = spec.short_name != '\0'
                           ? absl::StrCat("-", std::string(1, spec.short_name), ", ")
                           : std::string("    ");
    absl::StrAppend(&text, "--", spec.name);
    if (!spec.value_name.empty()) absl::StrAppend(&text, " ", spec.value_name);
    width = std::max(width, text.size());
    left.push_back(std::move(text));
  }
  std::string out;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    absl::StrAppend(&out, "  ", left[i], std::string(width - left[i].size() + 2, ' '),
                    specs[i].help, specs[i].repeated ? " (repeatable)" : "", "\n");
  }
  return out;
}

}  // namespace motionq::cli
