#pragma once
// Both wheels' speed controllers (KoreMotor over I2C on the robot, the
// dynamic model on the desktop).
#include <cstdint>

namespace korevo::hal {

struct Odometry {
  std::int32_t left = 0, right = 0;  // wheel position registers, encoder units
  std::int64_t time_us = 0;          // when they were read
};

// The change of a position register between two reads, correct across the
// 32-bit counter wrapping (and free of signed overflow).
inline std::int32_t counts_delta(std::int32_t now, std::int32_t before) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(now) - static_cast<std::uint32_t>(before));
}

class Motors {
 public:
  virtual ~Motors() = default;
  // Speed set points of the left and right wheels in m/s, Q16.16. False when
  // the command could not be delivered.
  virtual bool set_wheel_speeds(std::int32_t left_q16, std::int32_t right_q16) = 0;
  // Stops both wheels; must work in any state and never throw.
  virtual void stop() = 0;
  virtual bool read_odometry(Odometry& out) = 0;
};

}  // namespace korevo::hal
