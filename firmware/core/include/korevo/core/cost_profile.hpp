#pragma once
// Robot time of a program: each executed primitive costs XScale cycles as a
// function of its operation, the elements it touches and its mask side. The
// profile is plain data; firmware/config reads and writes it as TOML
// (format in docs/cost-profile.md).
#include <cstdint>

#include "korevo/core/primitives.hpp"

namespace korevo {

// cycles = base + per_pixel_q8 * pixels / 256. "pixels" is the output's element
// count for a matrix result and the input's for a reduction (CoGH, CoGV, MMEAN).
struct CostTerm {
  std::int32_t base = 0;
  std::int32_t per_pixel_q8 = 0;
  constexpr std::int64_t cycles(std::int64_t pixels) const { return base + (per_pixel_q8 * pixels) / 256; }
};

// One cost entry per signature, and for the windowed filters one per mask side.
// Entry names (the profile's keys) are the operator and its argument letters,
// with the side for filters: "ADD.MS", "MEDIAN.5", "CoGH", "IMAGE".
constexpr bool is_windowed(Op op) {
  return op == Op::MAX || op == Op::MIN || op == Op::MEAN || op == Op::MEDIAN || op == Op::STDV || op == Op::CONV;
}

// Leaves cost nothing by convention: their parent's base includes fetching
// them (docs/cost-profile.md). Calibration measures every other entry.
constexpr bool is_free_leaf(Op op) {
  return op == Op::IMAGE || op == Op::Constant || op == Op::MaskConstant || op == Op::READ || op == Op::LASTOMEGA ||
         op == Op::LASTV;
}

// Some filters have a second entry a side, because the robot's kernel
// depends on the input (kernels.hpp, kernels::FilterRoute): MEDIAN 5x5 and
// 7x7 run a histogram on inputs whose values span at most 256 and a sorting
// network on wider ones ("MEDIAN.5", "MEDIAN.5.wide"); STDV runs in 32 bits
// while every |element| < 32768 / n and in 64 bits beyond ("STDV.3",
// "STDV.3.wide"). The interpreter charges the one the robot runs.
constexpr bool has_wide_entry(Op op, int side) { return (op == Op::MEDIAN && side > 3) || op == Op::STDV; }
constexpr int first_wide_side(Op op) { return op == Op::MEDIAN ? 5 : 3; }
constexpr int cost_entries_of(Op op) {
  if (!is_windowed(op)) return 1;
  int n = 3;
  for (int side = 3; side <= 7; side += 2) n += has_wide_entry(op, side) ? 1 : 0;
  return n;
}

struct CostEntries {
  std::uint8_t first[kSignatureCount]{};  // first entry of each signature
  int count = 0;
};
constexpr CostEntries make_cost_entries() {
  CostEntries e;
  for (int s = 0; s < kSignatureCount; ++s) {
    e.first[s] = static_cast<std::uint8_t>(e.count);
    e.count += cost_entries_of(kSignatures[s].op);
  }
  return e;
}
inline constexpr CostEntries kCostEntries = make_cost_entries();
inline constexpr int kCostEntryCount = kCostEntries.count;

// Entry of signature `sig`; `side` (3, 5, 7) selects the filters' variant,
// `wide` the wide-input entry where there is one (has_wide_entry).
constexpr int cost_entry(int sig, int side = 3, bool wide = false) {
  const Op op = kSignatures[sig].op;
  if (!is_windowed(op)) return kCostEntries.first[sig];
  if (wide && has_wide_entry(op, side)) return kCostEntries.first[sig] + 3 + (side - first_wide_side(op)) / 2;
  return kCostEntries.first[sig] + (side - 3) / 2;
}

// Writes the entry's name ("MEDIAN.5", "STDV.7.wide") into out (at least 24 bytes).
void cost_entry_name(int entry, char* out);

// What one evaluation was charged for, entry by entry: the number of times
// and the pixels summed over them. Under a profile whose per_pixel terms are
// whole cycles, the evaluation's cycles are sum(base * calls + per_pixel *
// pixels); calibration fits a measured profile on these counts.
struct CostTally {
  std::int64_t calls[kCostEntryCount]{};
  std::int64_t pixels[kCostEntryCount]{};
  void clear() { *this = CostTally{}; }
  void add(int entry, std::int64_t n) {
    ++calls[entry];
    pixels[entry] += n;
  }
};

struct CostProfile {
  CostTerm op[kCostEntryCount];
  CostTerm frame_readout;                 // copying the camera's Y plane into IMAGE
  std::int32_t loop_overhead_cycles = 0;  // the controller loop around one evaluation
  std::int32_t motor_command_us = 0;      // I2C time of both motors' set-point writes
  std::int32_t cpu_hz = 400'000'000;
};

}  // namespace korevo
