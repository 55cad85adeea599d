#pragma once
// The devices a controller receives, bundled (ArduPilot's HAL object): the
// robot and the simulation are two boards.
#include "korevo/hal/camera.hpp"
#include "korevo/hal/clock.hpp"
#include "korevo/hal/motors.hpp"

namespace korevo::hal {

struct Board {
  Camera& camera;
  Motors& motors;
  Clock& clock;
};

}  // namespace korevo::hal
