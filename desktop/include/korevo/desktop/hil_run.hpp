#pragma once
// The desktop's side of a hardware-in-the-loop run (korevo hil): the
// simulated world renders each frame the robot would see, the robot
// evaluates the program on it and answers, and the world goes on with the
// robot's outputs. The loop is the robot's own (controller::Controller) with
// the robot as its evaluation seam. Lock-step: robot time advances by the
// robot's measured read-out and evaluation time (plus the profile's loop
// overhead and motor I2C time), never by the network's round trip. The
// desktop's own interpreter evaluates every frame too, for the bit-for-bit
// check and the predicted time.
#include <cstdint>
#include <string>
#include <vector>

#include "korevo/calibration/samples.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/kinematics.hpp"
#include "korevo/hil/connection.hpp"
#include "korevo/desktop/simulation.hpp"

namespace korevo::desktop {

struct HilOptions {
  int repeats = 1;                 // evaluations the robot times per frame (coarse clocks)
  int answer_timeout_ms = 10'000;  // for Ready and each Answer
};

struct HilStep {
  std::uint32_t sequence = 0;
  std::int64_t start_us = 0;                 // robot time
  std::int64_t predicted_cycles = 0;         // read-out and evaluation under the desktop's profile
  double predicted_us = 0, measured_us = 0;  // the same, predicted and measured on the robot
  std::uint64_t readout_ns = 0, program_ns = 0;
  bool identical = false;                 // ok, omega and V equal the desktop's bit for bit
  bool cycles_equal = false;              // the robot's cycle count equals the desktop's
  std::int32_t omega_q16 = 0, v_q16 = 0;  // the robot's
  std::int32_t desktop_omega_q16 = 0, desktop_v_q16 = 0;
  double round_trip_us = 0;          // wall time of Frame to Answer
  calibration::SampleCounts counts;  // what the profile charged (for a refit)
};

struct HilReport {
  bool completed = false;  // the run reached its end and the robot said Bye
  std::string error;       // why not
  hil::Ready robot;
  std::vector<HilStep> steps;
  RunResult result;
};

// The run of `sim` (built by a Twin), `program` on the robot at the other
// end of `robot_link`.
HilReport run_hil(hil::Connection& robot_link, Simulation& sim, const Program& program, Interpreter& interpreter,
                  const HilOptions& options);

// The run's steps as timing samples (one program and one read-out sample a
// frame) for fit_profile.
calibration::TimingSamples hil_timing_samples(const HilReport& report, int width, int height);

}  // namespace korevo::desktop
