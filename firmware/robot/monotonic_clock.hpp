#pragma once
// The robot program's own clock (CLOCK_MONOTONIC) for what it times itself:
// the watchdog, the HIL session's limits, the calibration's timings. The
// controller loop reads time through hal::Syscalls instead, so that tests
// can drive it.
#include <time.h>

#include <cstdint>

namespace korevo::robot {

inline std::int64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return std::int64_t{t.tv_sec} * 1'000'000'000 + t.tv_nsec;
}

}  // namespace korevo::robot
