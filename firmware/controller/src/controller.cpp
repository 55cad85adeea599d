#include "korevo/controller/controller.hpp"

#include "korevo/core/yuv420.hpp"

namespace korevo::controller {

const char* step_status_name(StepStatus s) {
  switch (s) {
    case StepStatus::Ok: return "ok";
    case StepStatus::CameraTimeout: return "camera timeout";
    case StepStatus::CameraFault: return "camera fault";
    case StepStatus::BadFrame: return "bad frame";
    case StepStatus::EvalFailed: return "evaluation failed";
    case StepStatus::MotorFault: return "motor fault";
  }
  return "?";
}

Controller::Controller(hal::Board board, Interpreter& interpreter, const ControllerConfig& config)
    : board_(board), interp_(interpreter), config_(config) {}

StepReport Controller::stop(StepReport r, StepStatus why) {
  board_.motors.stop();
  r.status = why;
  r.command = DriveCommand{};
  r.end_us = board_.clock.now_us();
  return r;
}

StepReport Controller::step(const Program& program) {
  const CostProfile& cost = interp_.profile();
  StepReport r;
  hal::Frame frame;
  const hal::CameraStatus cs = board_.camera.next_frame(board_.clock.now_us() + config_.frame_timeout_us, frame);
  r.start_us = board_.clock.now_us();
  if (cs == hal::CameraStatus::Timeout) return stop(r, StepStatus::CameraTimeout);
  if (cs != hal::CameraStatus::Ok) return stop(r, StepStatus::CameraFault);
  r.sequence = frame.sequence;
  r.capture_us = frame.capture_us;

  const Yuv420Frame yuv{frame.data, frame.size, frame.width, frame.height, frame.bytes_per_line};
  if (!yuv420_valid(yuv) || !interp_.set_image(frame.data, frame.width, frame.height, frame.bytes_per_line))
    return stop(r, StepStatus::BadFrame);
  board_.clock.elapse(interp_.image_cycles(), cost.cpu_hz);

  const EvalResult e = interp_.run(program);
  r.program_cycles = e.cycles;
  board_.clock.elapse(e.cycles + cost.loop_overhead_cycles, cost.cpu_hz);
  if (!e.ok) return stop(r, StepStatus::EvalFailed);

  r.command = drive_command(e.omega, e.v, config_.limits);
  const bool delivered = board_.motors.set_wheel_speeds(r.command.left, r.command.right);
  board_.clock.elapse(std::int64_t{cost.motor_command_us} * cost.cpu_hz / 1'000'000, cost.cpu_hz);
  if (!delivered) return stop(r, StepStatus::MotorFault);
  r.end_us = board_.clock.now_us();
  return r;
}

}  // namespace korevo::controller
