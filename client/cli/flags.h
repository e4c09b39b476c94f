// Command-line flag parsing for the motionq CLI: GNU-style long flags ("--name value" or
// "--name=value"), optional one-letter aliases ("-k 5"), repeatable flags, positionals, and
// "--" to end the flags. Unknown flags, missing values and misplaced arguments are
// INVALID_ARGUMENT with a message naming the argument (the CLI's usage error, exit 2).
// Pure functions and value types; thread-safe.
#ifndef MOTIONQ_CLIENT_CLI_FLAGS_H_
#define MOTIONQ_CLIENT_CLI_FLAGS_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace motionq::cli {

struct FlagSpec {
  std::string name;        // without the leading "--"
  char short_name = '\0';  // '\0': none
  std::string value_name;  // empty: a boolean switch that takes no value
  std::string help;
  bool repeated = false;
};

class ParsedArgs {
 public:
  bool Has(absl::string_view name) const { return values_.contains(std::string(name)); }
  // The last value given, or `fallback` if the flag is absent.
  std::string Get(absl::string_view name, absl::string_view fallback = "") const;
  // Every value of a repeated flag, in order.
  std::vector<std::string> GetAll(absl::string_view name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

  // Integer value of `name` in [min, max], or `fallback` if absent; INVALID_ARGUMENT otherwise.
  absl::StatusOr<int64_t> GetInt(absl::string_view name, int64_t fallback, int64_t min,
                                 int64_t max) const;
  // Finite value of `name` in [min, max], or `fallback` if absent.
  absl::StatusOr<double> GetDouble(absl::string_view name, double fallback, double min,
                                   double max) const;

  void Add(const std::string& name, std::string value) {
    values_[name].push_back(std::move(value));
  }
  void AddPositional(std::string value) { positionals_.push_back(std::move(value)); }

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positionals_;
};

absl::StatusOr<ParsedArgs> ParseFlags(const std::vector<FlagSpec>& specs,
                                      const std::vector<std::string>& args);

// "  --name VALUE, -k    help" lines, aligned, one per flag.
std::string FlagHelp(const std::vector<FlagSpec>& specs);

// Parses a decimal integer in [min, max]; `what` names it in the error.
absl::StatusOr<int64_t> ParseInt(absl::string_view text, absl::string_view what, int64_t min,
                                 int64_t max);

}  // namespace motionq::cli

#endif  // MOTIONQ_CLIENT_CLI_FLAGS_H_
