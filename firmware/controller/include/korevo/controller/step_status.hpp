#pragma once
// What became of one control step; telemetry records carry it as a byte.
#include <cstdint>

namespace korevo::controller {

enum class StepStatus : std::uint8_t {
  Ok,
  CameraTimeout,  // no frame within the frame deadline: motors stopped
  CameraFault,    // motors stopped
  BadFrame,       // geometry the interpreter cannot take, or a short buffer: motors stopped
  EvalFailed,     // the program could not run (limits): motors stopped
  MotorFault,     // the set point was not delivered: motors stopped
};
inline constexpr int kStepStatusCount = 6;  // a status byte at or over it is no step's

const char* step_status_name(StepStatus s);

}  // namespace korevo::controller
