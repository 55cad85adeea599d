#pragma once
// The controller loop, the same on the robot, in the simulation and in
// hardware-in-the-loop runs: take the newest frame, evaluate the program on
// its Y plane, turn (omega, V) into wheel speeds by equation 3, command the
// motors, and account the robot time each part costs. Any fault stops the
// motors. A step allocates nothing.
//
// The evaluation is a seam (FrameEvaluator): on the robot and in the
// simulation it is the local interpreter, charged by the cost profile; in a
// HIL run it is the robot over the network, charged by the time the robot
// measured (desktop/hil_run.hpp).
#include <cstdint>

#include "korevo/core/cost_profile.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/kinematics.hpp"
#include "korevo/core/program.hpp"
#include "korevo/controller/step_status.hpp"
#include "korevo/hal/board.hpp"

namespace korevo::controller {

struct StepReport {
  StepStatus status = StepStatus::Ok;
  std::uint32_t sequence = 0;   // the frame used
  std::int64_t capture_us = 0;  // its capture time
  std::int64_t start_us = 0;    // robot time when the frame was taken
  std::int64_t end_us = 0;      // robot time after the motor command
  std::int64_t program_cycles = 0;
  DriveCommand command;  // what was sent (zero when stopped)
  ProgramState state;    // the state registers after the evaluation
};

// A camera silent this long is a fault (the robot's loop sets its own,
// shorter than its watchdog's deadline).
inline constexpr std::int64_t kFrameTimeoutUs = 200'000;

struct ControllerConfig {
  DriveLimits limits;
  std::int64_t frame_timeout_us = kFrameTimeoutUs;
};

// The program's outputs for one frame and the robot cycles they took.
struct FrameOutputs {
  bool frame_ok = true;  // the evaluator could take the frame (else BadFrame)
  bool ok = false;       // the program ran (else EvalFailed)
  Fixed omega = 0, v = 0;
  std::int64_t readout_cycles = 0;  // the frame's read-out into the interpreter
  std::int64_t program_cycles = 0;  // the evaluation
  ProgramState state;               // the state primitives' registers after it
};

class FrameEvaluator {
 public:
  virtual ~FrameEvaluator() = default;
  // `program` on `frame` (a valid YUV420 frame).
  virtual FrameOutputs evaluate(const Program& program, const hal::Frame& frame) = 0;
  // The loop's own costs (loop overhead, the motor command, the clock rate).
  virtual const CostProfile& profile() const = 0;
};

// The local interpreter, charged by its cost profile.
class LocalEvaluator final : public FrameEvaluator {
 public:
  explicit LocalEvaluator(Interpreter& interpreter) : interp_(interpreter) {}
  FrameOutputs evaluate(const Program& program, const hal::Frame& frame) override;
  const CostProfile& profile() const override { return interp_.profile(); }

 private:
  Interpreter& interp_;
};

class Controller {
 public:
  Controller(hal::Board board, FrameEvaluator& evaluator, const ControllerConfig& config);

  // One pass of the loop with `program` (which passed check_program).
  StepReport step(const Program& program);

 private:
  StepReport stop(StepReport r, StepStatus why);

  hal::Board board_;
  FrameEvaluator& eval_;
  ControllerConfig config_;
};

}  // namespace korevo::controller
