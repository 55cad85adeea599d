#pragma once
// korevo-robot run: the controller loop shared with the simulation, on the
// robot's board (V4L2 camera, KoreMotors, the monotonic clock), with its
// safety: SIGINT and SIGTERM stop the motors before exit; a watchdog thread
// stops them when the loop misses its deadline; a run-time limit; any
// unrecoverable fault leaves them stopped. Per step a telemetry record goes
// to a ring in a file mapped shared, which survives a crash of the loop.
// Nothing allocates inside the loop once it has started.
#include <cstdint>
#include <csignal>
#include <cstdio>
#include <string>

#include "korevo/config/config.hpp"
#include "korevo/core/program.hpp"
#include "korevo/hal/koremotor.hpp"
#include "korevo/hal/syscalls.hpp"
#include "korevo/hal/v4l2_camera.hpp"
#include "stop_signals.hpp"

namespace korevo::robot {

struct RunOptions {
  double seconds = 0;                  // 0: until stopped
  std::int64_t watchdog_us = 200'000;  // the loop's deadline
  std::string telemetry_path = "korevo-telemetry.bin";
  std::uint32_t telemetry_capacity = 36'000;  // records: 20 minutes at 30 FPS
  // Called after every step (tests count allocations with it).
  void (*on_step)(void* context, std::uint64_t step) = nullptr;
  void* context = nullptr;
};

struct RunReport {
  int exit_code = 0;  // 0: ran to its end or was stopped by a signal
  std::uint64_t steps = 0;
  std::string stopped_by;  // "time limit", "SIGTERM", "SIGINT", or the fault
  std::uint32_t watchdog_trips = 0, camera_faults = 0;
};

// `camera_sys`: the camera's calls when they differ (libv4l2); nullptr: `sys`.
RunReport run_robot(hal::Syscalls& sys, const config::RobotSetup& setup, const Program& program,
                    const RunOptions& options, std::FILE* log, hal::Syscalls* camera_sys = nullptr);

// The drivers' settings from the robot description.
hal::V4l2Settings camera_settings(const config::RobotDescription& robot);
hal::KoreMotorSettings motor_settings(const config::RobotDescription& robot);

}  // namespace korevo::robot
