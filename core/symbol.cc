#include "core/symbol.h"

namespace motionq {

std::string_view SymbolName(Symbol symbol) {
  switch (symbol) {
    case Symbol::kNull:
      return "null";
    case Symbol::kT:
      return "T";
    case Symbol::kA:
      return "A";
    case Symbol::kL:
      return "L";
    case Symbol::kTA:
      return "TA";
    case Symbol::kTL:
      return "TL";
    case Symbol::kAL:
      return "AL";
    case Symbol::kTAL:
      return "TAL";
  }
  return "unknown";
}

}  // namespace motionq
