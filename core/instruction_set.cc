#include "core/instruction_set.h"

namespace motionq {

std::string_view InstructionSetName(InstructionSet instruction_set) {
  switch (instruction_set) {
    case InstructionSet::kBaseline:
      return "baseline";
    case InstructionSet::kAvx2:
      return "avx2";
    case InstructionSet::kAvx512:
      return "avx512";
  }
  return "unknown";
}

bool IsSupported(InstructionSet instruction_set) {
  __builtin_cpu_init();  // in case this runs before the constructors that initialise it
  switch (instruction_set) {
    case InstructionSet::kBaseline:
      return true;
    case InstructionSet::kAvx2:
      return __builtin_cpu_supports("avx2");
    case InstructionSet::kAvx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw");
  }
  return false;
}

InstructionSet FastestInstructionSet() {
  // Asked for on every batch of the DTW kernel (a default argument): found once.
  static const InstructionSet fastest = [] {
    for (InstructionSet candidate : {InstructionSet::kAvx512, InstructionSet::kAvx2}) {
      if (IsSupported(candidate)) return candidate;
    }
    return InstructionSet::kBaseline;
  }();
  return fastest;
}

std::vector<InstructionSet> SupportedInstructionSets() {
  std::vector<InstructionSet> supported;
  for (InstructionSet candidate :
       {InstructionSet::kBaseline, InstructionSet::kAvx2, InstructionSet::kAvx512}) {
    if (IsSupported(candidate)) supported.push_back(candidate);
  }
  return supported;
}

}  // namespace motionq
