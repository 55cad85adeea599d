#pragma once
// The interpreter's fixed limits. Every buffer is sized from these once; the
// loader refuses a program that would exceed them and the evolver builds
// programs within them.
#include <cstddef>
#include <cstdint>

#ifndef KOREVO_MAX_WIDTH
#define KOREVO_MAX_WIDTH 160
#endif
#ifndef KOREVO_MAX_HEIGHT
#define KOREVO_MAX_HEIGHT 120
#endif

namespace korevo {

inline constexpr int kMaxWidth = KOREVO_MAX_WIDTH;
inline constexpr int kMaxHeight = KOREVO_MAX_HEIGHT;
inline constexpr int kMaxPixels = kMaxWidth * kMaxHeight;

inline constexpr int kMaxNodes = 512;  // nodes of one program, ROOT included
inline constexpr int kMaxDepth = 17;   // a single node has depth 1 (Koza / Open BEAGLE)
inline constexpr int kMaxMasks = 32;   // CONV mask constants of one program
// Matrix temporaries alive at once. The loader counts what each program needs
// and refuses more; the worst case we know within the depth limit, a chain of
// matrix ADDs whose arguments are both computed, needs 15 (see tests).
inline constexpr int kMatrixSlots = 20;
// Scalar registers a program keeps between frames (READ, WRITE), zero at the
// start of every run.
inline constexpr int kStateRegisters = 4;
inline constexpr int kMaxMaskSide = 7;  // masks are 3x3, 5x5 or 7x7
inline constexpr int kMaxFilterPad = kMaxMaskSide / 2;

static_assert(kMaxWidth >= 1 && kMaxHeight >= 1 && kMaxWidth <= 4096 && kMaxHeight <= 4096);
static_assert(kMatrixSlots <= 32, "slot allocation uses a 32-bit mask");

}  // namespace korevo
