#pragma once
// A board for testing the controller loop: a clock that only moves when told,
// a camera that captures a fixed image every frame period of robot time, and
// motors that record what they are told. Pure test doubles: the real drivers
// and the simulation come with their own issues.
#include <cstdint>
#include <vector>

#include "korevo/core/yuv420.hpp"
#include "korevo/hal/board.hpp"

namespace korevo::test {

class ManualClock : public hal::Clock {
 public:
  std::int64_t now_us() override { return now; }
  void elapse(std::int64_t cycles, std::int32_t cpu_hz) override { now += cycles * 1'000'000 / cpu_hz; }
  std::int64_t now = 0;
};

// Frame k is captured at k * period_us; next_frame returns the newest one
// captured by now, or advances the clock to the next capture (up to the
// deadline), as a blocking wait would.
class PeriodicCamera : public hal::Camera {
 public:
  PeriodicCamera(ManualClock& clock, std::vector<std::uint8_t> yuv, int w, int h, std::int64_t period_us)
      : clock_(clock), yuv_(std::move(yuv)), w_(w), h_(h), period_(period_us) {}

  hal::CameraStatus next_frame(std::int64_t deadline_us, hal::Frame& out) override {
    if (fault) return hal::CameraStatus::Fault;
    std::int64_t newest = clock_.now / period_;
    if (newest <= last_) {
      const std::int64_t next_capture = (last_ + 1) * period_;
      if (stalled || next_capture > deadline_us) {
        clock_.now = deadline_us;
        return hal::CameraStatus::Timeout;
      }
      clock_.now = next_capture;
      newest = last_ + 1;
    }
    last_ = newest;
    out = {yuv_.data(), yuv_.size(), w_, h_, w_, newest * period_, static_cast<std::uint32_t>(newest)};
    return hal::CameraStatus::Ok;
  }

  bool fault = false, stalled = false;

 private:
  ManualClock& clock_;
  std::vector<std::uint8_t> yuv_;
  int w_, h_;
  std::int64_t period_;
  std::int64_t last_ = -1;
};

class RecordingMotors : public hal::Motors {
 public:
  bool set_wheel_speeds(std::int32_t l, std::int32_t r) override {
    left = l;
    right = r;
    ++commands;
    return !refuse;
  }
  void stop() override {
    left = right = 0;
    ++stops;
  }
  bool read_odometry(hal::Odometry& out) override {
    out = {};
    return true;
  }
  std::int32_t left = 0, right = 0;
  int commands = 0, stops = 0;
  bool refuse = false;
};

// A 160x120 YUV420 frame: the Y plane from `gray`, neutral chroma.
inline std::vector<std::uint8_t> yuv_from_gray(const std::vector<std::uint8_t>& gray, int w, int h) {
  std::vector<std::uint8_t> f(gray);
  f.resize(yuv420_bytes(w, h, w), 128);
  return f;
}

}  // namespace korevo::test
