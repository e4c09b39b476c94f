#include "util/option_names.h"

namespace motionq {

int FindOptionName(std::span<const OptionName> names, std::string_view text) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (text == names[i].name || (!names[i].old_name.empty() && text == names[i].old_name)) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

std::string OptionNameList(std::span<const OptionName> names) {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) list += i + 1 == names.size() ? " or " : ", ";
    list += names[i].name;
  }
  return list;
}

}  // namespace motionq
