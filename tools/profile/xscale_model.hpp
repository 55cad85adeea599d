#pragma once
// A static timing model of the Intel XScale core (PXA255), applied to the
// instructions qemu-arm executes. Cycle weights per instruction class, from the
// XScale core developer's manual (single issue, 7-stage pipeline):
//   data processing 1; shift by a register 2; load 1 + 1 average load-use stall
//   (latency 3, partly hidden by scheduling); store 1; LDM/STM 1 + 1 per
//   register; branch 1.5 (predicted 1, about 1 in 8 mispredicted at +4);
//   write to pc (BX, LDR pc, LDM with pc, MOV pc) 5; MUL/MLA 2; long multiplies
//   3; 16x16 DSP multiplies 1.
// Left out: cache and TLB misses (a 160x120 int16 matrix exceeds the 32 KB data
// cache), write-buffer stalls, exact branch prediction, result latencies of
// multiplies. Expected error: about +-30% on small working sets; an
// underestimate on large images where memory traffic dominates.
#include <cstdint>
#include <string_view>

namespace korevo::profile {

enum class InsnClass : std::uint8_t {
  Alu,
  AluRegShift,
  Load,
  Store,
  LoadMultiple,
  StoreMultiple,
  Branch,
  PcWrite,
  Mul,
  MulLong,
  MulDsp,
  Count_
};
inline constexpr int kInsnClassCount = static_cast<int>(InsnClass::Count_);
inline constexpr const char* kInsnClassNames[kInsnClassCount] = {
    "alu", "alu_regshift", "load", "store", "ldm", "stm", "branch", "pc_write", "mul", "mul_long", "mul_dsp"};

struct Classified {
  InsnClass cls;
  int registers = 0;  // for LDM / STM: registers transferred
  bool writes_pc = false;
};

// Classifies one instruction from qemu's disassembly ("ldrbeq", "r3, [r1, #1]").
Classified classify(std::string_view mnemonic, std::string_view operands);

// Cycles of one instruction, in tenths of a cycle.
int cycles_x10(const Classified& c);

}  // namespace korevo::profile
