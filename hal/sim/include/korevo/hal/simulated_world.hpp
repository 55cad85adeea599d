#pragma once
// What the simulated board needs from a simulation. desktop/ implements it
// (korevo::desktop::Simulation); hal/ never includes desktop/.
#include <cstdint>

#include "korevo/hal/motors.hpp"

namespace korevo::hal {

class SimulatedWorld {
 public:
  // How many frames back the board may ask render() for.
  static constexpr std::uint32_t kCaptureHistory = 16;

  virtual ~SimulatedWorld() = default;
  // Integrates the physics up to robot time `t_ns` (never backwards).
  virtual void advance_to(std::int64_t t_ns) = 0;
  // The shutter opens now: remember what the camera sees as frame `sequence`.
  virtual void capture(std::uint32_t sequence) = 0;
  // Renders frame `sequence` (captured at most kCaptureHistory frames ago)
  // as YUV420 (width * height * 3 / 2 bytes, stride = width).
  virtual void render(std::uint32_t sequence, std::uint8_t* yuv420) = 0;
  // Wheel set points in m/s, Q16.16, written to the motors now.
  virtual void command_wheels(std::int32_t left_q16, std::int32_t right_q16) = 0;
  virtual Odometry odometry() = 0;
};

}  // namespace korevo::hal
