#include "korevo/controller/controller.hpp"

#include "korevo/core/yuv420.hpp"

namespace korevo::controller {

const char* step_status_name(StepStatus s) {
  switch (s) {
    case StepStatus::Ok:
      return "ok";
    case StepStatus::CameraTimeout:
      return "camera timeout";
    case StepStatus::CameraFault:
      return "camera fault";
    case StepStatus::BadFrame:
      return "bad frame";
    case StepStatus::EvalFailed:
      return "evaluation failed";
    case StepStatus::MotorFault:
      return "motor fault";
  }
  return "?";
}

FrameOutputs LocalEvaluator::evaluate(const Program& program, const hal::Frame& frame) {
  FrameOutputs o;
  o.frame_ok = interp_.set_image(frame.data, frame.width, frame.height, frame.bytes_per_line);
  if (!o.frame_ok) return o;
  o.readout_cycles = interp_.image_cycles();
  const EvalResult e = interp_.run(program);
  o.ok = e.ok;
  o.omega = e.omega;
  o.v = e.v;
  o.program_cycles = e.cycles;
  o.state = interp_.state();
  return o;
}

Controller::Controller(hal::Board board, FrameEvaluator& evaluator, const ControllerConfig& config)
    : board_(board), eval_(evaluator), config_(config) {}

StepReport Controller::stop(StepReport r, StepStatus why) {
  board_.motors.stop();
  r.status = why;
  r.command = DriveCommand{};
  r.end_us = board_.clock.now_us();
  return r;
}

StepReport Controller::step(const Program& program) {
  const CostProfile& cost = eval_.profile();
  StepReport r;
  hal::Frame frame;
  const hal::CameraStatus cs = board_.camera.next_frame(board_.clock.now_us() + config_.frame_timeout_us, frame);
  r.start_us = board_.clock.now_us();
  if (cs == hal::CameraStatus::Timeout) return stop(r, StepStatus::CameraTimeout);
  if (cs != hal::CameraStatus::Ok) return stop(r, StepStatus::CameraFault);
  r.sequence = frame.sequence;
  r.capture_us = frame.capture_us;

  const Yuv420Frame yuv{frame.data, frame.size, frame.width, frame.height, frame.bytes_per_line};
  if (!yuv420_valid(yuv)) return stop(r, StepStatus::BadFrame);
  const FrameOutputs e = eval_.evaluate(program, frame);
  if (!e.frame_ok) return stop(r, StepStatus::BadFrame);
  board_.clock.elapse(e.readout_cycles, cost.cpu_hz);
  r.program_cycles = e.program_cycles;
  r.state = e.state;
  board_.clock.elapse(e.program_cycles + cost.loop_overhead_cycles, cost.cpu_hz);
  if (!e.ok) return stop(r, StepStatus::EvalFailed);

  r.command = drive_command(e.omega, e.v, config_.limits);
  const bool delivered = board_.motors.set_wheel_speeds(r.command.left, r.command.right);
  board_.clock.elapse(std::int64_t{cost.motor_command_us} * cost.cpu_hz / 1'000'000, cost.cpu_hz);
  if (!delivered) return stop(r, StepStatus::MotorFault);
  r.end_us = board_.clock.now_us();
  return r;
}

}  // namespace korevo::controller
