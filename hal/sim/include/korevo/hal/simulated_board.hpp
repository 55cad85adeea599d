#pragma once
// The simulation as just another board (ArduPilot's SITL): a camera that
// captures a frame every period of robot time and delivers it after its
// latency, motors that pass set points to the simulated world, and a clock
// that only moves when the controller spends cycles or waits for a frame.
// Moving the clock is what advances the world (lock-step), so a run gives the
// same result at any speed. Nothing here allocates after construction.
#include <cstdint>
#include <vector>

#include "korevo/hal/board.hpp"
#include "korevo/hal/simulated_world.hpp"

namespace korevo::hal {

struct SimulatedCameraTiming {
  int width = 160, height = 120;
  std::int64_t period_ns = 33'333'333;  // 30 FPS
  std::int64_t latency_ns = 0;          // capture to delivery
  std::int64_t phase_ns = 0;            // time of frame 0's capture
};

class SimulatedBoard final : public Camera, public Motors, public Clock {
 public:
  SimulatedBoard(SimulatedWorld& world, const SimulatedCameraTiming& timing);

  Board board() { return Board{*this, *this, *this}; }

  // Clock
  std::int64_t now_us() override { return now_ns_ / 1000; }
  void elapse(std::int64_t cycles, std::int32_t cpu_hz) override;
  std::int64_t now_ns() const { return now_ns_; }
  // Lets robot time pass without computing (an idle robot, a test).
  void wait_until_ns(std::int64_t t_ns);

  // Camera
  CameraStatus next_frame(std::int64_t deadline_us, Frame& out) override;

  // Motors
  bool set_wheel_speeds(std::int32_t left_q16, std::int32_t right_q16) override;
  void stop() override;
  bool read_odometry(Odometry& out) override;

  std::uint32_t frames_captured() const { return captured_; }
  std::uint32_t frames_delivered() const { return delivered_; }

 private:
  std::int64_t capture_time_ns(std::uint32_t sequence) const {
    return timing_.phase_ns + static_cast<std::int64_t>(sequence) * timing_.period_ns;
  }

  SimulatedWorld& world_;
  SimulatedCameraTiming timing_;
  std::vector<std::uint8_t> frame_;
  std::int64_t now_ns_ = 0;
  std::int64_t cycle_remainder_ = 0;  // cycles * 1e9 not yet a whole nanosecond
  std::uint32_t captured_ = 0;        // frames 0 .. captured_ - 1 have been captured
  std::uint32_t delivered_ = 0;
  std::int64_t last_sequence_ = -1;  // last frame returned
};

}  // namespace korevo::hal
