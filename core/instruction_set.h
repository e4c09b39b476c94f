// The vector instruction sets the kernels are compiled for, each chosen at run time by what the
// CPU supports. Every kernel returns the same results on each of them, bit for bit; only the
// speed differs.
//
// Thread-safe, no state.
#ifndef MOTIONQ_CORE_INSTRUCTION_SET_H_
#define MOTIONQ_CORE_INSTRUCTION_SET_H_

#include <string_view>
#include <vector>

namespace motionq {

enum class InstructionSet { kBaseline, kAvx2, kAvx512 };

// Bytes of one vector register: 16, 32 or 64.
constexpr int RegisterBytes(InstructionSet instruction_set) {
  switch (instruction_set) {
    case InstructionSet::kAvx512:
      return 64;
    case InstructionSet::kAvx2:
      return 32;
    case InstructionSet::kBaseline:
      break;
  }
  return 16;
}

std::string_view InstructionSetName(InstructionSet instruction_set);
bool IsSupported(InstructionSet instruction_set);        // by this CPU and operating system
InstructionSet FastestInstructionSet();                  // of those supported
std::vector<InstructionSet> SupportedInstructionSets();  // baseline first

// Of one kernel's builds, the one for `instruction_set`, or the baseline one where the CPU lacks
// that set.
template <typename Kernel>
Kernel KernelFor(InstructionSet instruction_set, Kernel baseline, Kernel avx2, Kernel avx512) {
  switch (IsSupported(instruction_set) ? instruction_set : InstructionSet::kBaseline) {
    case InstructionSet::kAvx512:
      return avx512;
    case InstructionSet::kAvx2:
      return avx2;
    case InstructionSet::kBaseline:
      break;
  }
  return baseline;
}

}  // namespace motionq

#endif  // MOTIONQ_CORE_INSTRUCTION_SET_H_
