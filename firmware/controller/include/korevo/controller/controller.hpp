#pragma once
// The controller loop, the same on the robot and in the simulation: take the
// newest frame, evaluate the program on its Y plane, turn (omega, V) into
// wheel speeds by equation 3, command the motors, and account the robot time
// each part costs under the cost profile. Any fault stops the motors.
// A step allocates nothing.
#include <cstdint>

#include "korevo/core/cost_profile.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/kinematics.hpp"
#include "korevo/core/program.hpp"
#include "korevo/hal/board.hpp"

namespace korevo::controller {

enum class StepStatus : std::uint8_t {
  Ok,
  CameraTimeout,  // no frame within the frame deadline: motors stopped
  CameraFault,    // motors stopped
  BadFrame,       // geometry the interpreter cannot take, or a short buffer: motors stopped
  EvalFailed,     // the program could not run (limits): motors stopped
  MotorFault,     // the set point was not delivered: motors stopped
};

const char* step_status_name(StepStatus s);

struct StepReport {
  StepStatus status = StepStatus::Ok;
  std::uint32_t sequence = 0;     // the frame used
  std::int64_t capture_us = 0;    // its capture time
  std::int64_t start_us = 0;      // robot time when the frame was taken
  std::int64_t end_us = 0;        // robot time after the motor command
  std::int64_t program_cycles = 0;
  DriveCommand command;           // what was sent (zero when stopped)
};

struct ControllerConfig {
  DriveLimits limits;
  std::int64_t frame_timeout_us = 200'000;  // a camera silent this long is a fault
};

class Controller {
 public:
  Controller(hal::Board board, Interpreter& interpreter, const ControllerConfig& config);

  // One pass of the loop with `program` (which passed check_program).
  StepReport step(const Program& program);

 private:
  StepReport stop(StepReport r, StepStatus why);

  hal::Board board_;
  Interpreter& interp_;
  ControllerConfig config_;
};

}  // namespace korevo::controller
