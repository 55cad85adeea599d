#include "korevo/hal/simulated_board.hpp"

namespace korevo::hal {

SimulatedBoard::SimulatedBoard(SimulatedWorld& world, const SimulatedCameraTiming& timing)
    : world_(world), timing_(timing), frame_(static_cast<std::size_t>(timing.width) * timing.height * 3 / 2) {}

void SimulatedBoard::wait_until_ns(std::int64_t t_ns) {
  if (t_ns < now_ns_) return;
  // Every capture instant passed on the way is a shutter event of the world.
  while (capture_time_ns(captured_) <= t_ns) {
    world_.advance_to(capture_time_ns(captured_));
    world_.capture(captured_);
    ++captured_;
  }
  world_.advance_to(t_ns);
  now_ns_ = t_ns;
}

void SimulatedBoard::elapse(std::int64_t cycles, std::int32_t cpu_hz) {
  if (cycles <= 0 || cpu_hz <= 0) return;
  // Exact: the fraction of a nanosecond is carried to the next call.
  const std::int64_t total = cycles * 1'000'000'000 + cycle_remainder_;
  cycle_remainder_ = total % cpu_hz;
  wait_until_ns(now_ns_ + total / cpu_hz);
}

CameraStatus SimulatedBoard::next_frame(std::int64_t deadline_us, Frame& out) {
  wait_until_ns(now_ns_);  // a capture due at this very instant
  // The newest frame delivered by now: captured at least the latency ago.
  const std::int64_t ready_by = now_ns_ - timing_.latency_ns - timing_.phase_ns;
  std::int64_t newest = ready_by < 0 ? -1 : ready_by / timing_.period_ns;
  if (newest <= last_sequence_) {
    // None newer yet: wait for the next one, as a blocking read would.
    newest = last_sequence_ + 1;
    const std::int64_t ready_ns = capture_time_ns(static_cast<std::uint32_t>(newest)) + timing_.latency_ns;
    if (ready_ns > deadline_us * 1000) {
      wait_until_ns(deadline_us * 1000);
      return CameraStatus::Timeout;
    }
    wait_until_ns(ready_ns);
  }
  const auto sequence = static_cast<std::uint32_t>(newest);
  world_.render(sequence, frame_.data());
  last_sequence_ = newest;
  ++delivered_;
  out = Frame{frame_.data(),  frame_.size(), timing_.width,
              timing_.height, timing_.width, capture_time_ns(sequence) / 1000,
              sequence};
  return CameraStatus::Ok;
}

bool SimulatedBoard::set_wheel_speeds(std::int32_t left_q16, std::int32_t right_q16) {
  world_.command_wheels(left_q16, right_q16);
  return true;
}

void SimulatedBoard::stop() { world_.command_wheels(0, 0); }

bool SimulatedBoard::read_odometry(Odometry& out) {
  out = world_.odometry();
  out.time_us = now_us();
  return true;
}

}  // namespace korevo::hal
