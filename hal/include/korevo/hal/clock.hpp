#pragma once
// Robot time. The controller never reads the wall clock: it asks the Clock.
// On the robot, time passes by itself and `elapse` only notes the work done;
// in the simulation, `elapse` is what advances the world (lock-step), so a run
// gives the same result at any speed.
#include <cstdint>

namespace korevo::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic robot time in microseconds.
  virtual std::int64_t now_us() = 0;
  // `cycles` of the XScale at `cpu_hz` have been spent computing, or waiting
  // on a bus, since the last call.
  virtual void elapse(std::int64_t cycles, std::int32_t cpu_hz) = 0;
};

}  // namespace korevo::hal
