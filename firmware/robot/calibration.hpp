#pragma once
// korevo-robot calibrate: the measurements the desktop fits into a measured
// cost profile (timing) and into the motor model's parameters (motors).
// Raw samples only; the fits run on the desktop (korevo fit-profile,
// korevo fit-motors; docs/calibration.md).
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "korevo/calibration/samples.hpp"
#include "korevo/config/config.hpp"
#include "korevo/hal/koremotor.hpp"
#include "korevo/hal/syscalls.hpp"

namespace korevo::robot {

struct TimingOptions {
  int width = 160, height = 120;        // the camera's image; also measured at a half and a quarter of it
  std::int64_t sample_ns = 50'000'000;  // the least time of one sample (at least 20 clock ticks)
  int samples_per_case = 5;             // repeated, so the fit can reject the ones a scheduler interrupted
};

// Times every calibration program (calibration/plan.hpp) at three image
// sizes, the frame read-out, the controller loop on an in-memory camera, and,
// with `motors`, both motors' set-point writes (set points of 0). Counts
// come from the interpreter's tallies under `profile`.
bool measure_timing(const CostProfile& profile, const TimingOptions& options, hal::KoreMotors* motors,
                    calibration::TimingSamples& out, std::FILE* log);

struct MotorCalibrationOptions {
  // Both wheels' set point in turn, each held then released; alternating
  // signs bring the robot back near its start.
  std::vector<double> steps_mps = {0.05, -0.05, 0.10, -0.10, 0.20, -0.20};
  double hold_s = 1.5, rest_s = 1.0;
  std::int64_t period_us = 5000;  // position registers read this often
};

// Drives the speed steps and logs the position registers. Any fault, or a
// stop signal, stops the motors and returns false with `err`; the motors are
// stopped on every return.
bool calibrate_motors(hal::Syscalls& sys, hal::KoreMotors& motors, const config::RobotDescription& robot,
                      const MotorCalibrationOptions& options, calibration::MotorSamples& out, Error& err);

}  // namespace korevo::robot
