#include "robot_run.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cerrno>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "korevo/controller/controller.hpp"
#include "korevo/controller/telemetry.hpp"
#include "monotonic_clock.hpp"
#include "telemetry_file.hpp"

namespace korevo::robot {
namespace {

// On the robot time passes by itself: elapse() has nothing to do.
class RobotClock final : public hal::Clock {
 public:
  explicit RobotClock(hal::Syscalls& sys) : sys_(sys) {}
  std::int64_t now_us() override { return sys_.monotonic_us(); }
  void elapse(std::int64_t, std::int32_t) override {}

 private:
  hal::Syscalls& sys_;
};

// The motors shared by the loop and the watchdog thread.
class GuardedMotors final : public hal::Motors {
 public:
  explicit GuardedMotors(hal::KoreMotors& m) : m_(m) {}
  bool check_errors() {
    std::lock_guard<std::mutex> g(mutex_);
    return m_.check_errors();
  }
  bool set_wheel_speeds(std::int32_t l, std::int32_t r) override {
    std::lock_guard<std::mutex> g(mutex_);
    if (stop_requested()) {  // stopping: a step that was under way must not start the wheels again
      m_.stop();
      return true;
    }
    return m_.set_wheel_speeds(l, r);
  }
  Error error() {
    std::lock_guard<std::mutex> g(mutex_);
    return m_.error();
  }
  hal::KoreMotorStats stats() {
    std::lock_guard<std::mutex> g(mutex_);
    return m_.stats();
  }
  void stop() override {
    std::lock_guard<std::mutex> g(mutex_);
    m_.stop();
  }
  bool read_odometry(hal::Odometry& o) override {
    std::lock_guard<std::mutex> g(mutex_);
    return m_.read_odometry(o);
  }

 private:
  hal::KoreMotors& m_;
  std::mutex mutex_;
};

// Stops the motors when the loop has not beaten within the deadline (real
// time), and when a signal arrives, at once.
class Watchdog {
 public:
  Watchdog(hal::Motors& motors, std::int64_t deadline_us) : motors_(motors), deadline_us_(deadline_us) {
    beat();
    thread_ = std::thread([this] { run(); });
  }
  ~Watchdog() {
    done_.store(true);
    thread_.join();
  }
  // Milliseconds in 32 bits: 64-bit atomics would need libatomic on ARMv5.
  void beat() { last_beat_ms_.store(static_cast<std::uint32_t>(monotonic_ns() / 1'000'000)); }
  std::uint32_t trips() const { return trips_.load(); }

 private:
  void run() {
    bool tripped = false;
    while (!done_.load()) {
      // The beat first, then the clock: a beat between the two cannot make
      // the difference negative (and wrap).
      const std::uint32_t beat = last_beat_ms_.load();
      const auto since = static_cast<std::int32_t>(static_cast<std::uint32_t>(monotonic_ns() / 1'000'000) - beat);
      const std::int64_t late = std::int64_t{since > 0 ? since : 0} * 1000;
      if ((late > deadline_us_ || stop_requested()) && !tripped) {
        motors_.stop();
        trips_.fetch_add(stop_requested() ? 0 : 1);
        tripped = true;
      } else if (late <= deadline_us_ && !stop_requested()) {
        tripped = false;
      }
      timespec ts{0, 10'000'000};  // 10 ms
      nanosleep(&ts, nullptr);
    }
  }

  hal::Motors& motors_;
  std::int64_t deadline_us_;
  std::atomic<std::uint32_t> last_beat_ms_{0};
  std::atomic<std::uint32_t> trips_{0};
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace

hal::V4l2Settings camera_settings(const config::RobotDescription& r) {
  hal::V4l2Settings s;
  s.device = r.camera.device;
  s.width = r.camera.width;
  s.height = r.camera.height;
  s.fps = r.camera.fps;
  s.exposure = r.camera.exposure;
  s.gain = r.camera.gain;
  s.white_balance = r.camera.white_balance;
  return s;
}

hal::KoreMotorSettings motor_settings(const config::RobotDescription& r) {
  hal::KoreMotorSettings m;
  m.device = r.motors.i2c_device;
  m.left_address = r.motors.left_address;
  m.right_address = r.motors.right_address;
  m.invert_left = r.motors.invert_left;
  m.invert_right = r.motors.invert_right;
  m.units_per_mps = r.motors.units_per_mps;
  m.pid_kp = r.motors.pid_kp;
  m.pid_kd = r.motors.pid_kd;
  m.pid_ki = r.motors.pid_ki;
  m.sample_time = r.motors.sample_time;
  m.profile_max_speed = r.motors.profile_max_speed;
  m.profile_acceleration = r.motors.profile_acceleration;
  return m;
}

RunReport run_robot(hal::Syscalls& sys, const config::RobotSetup& setup, const Program& program, const RunOptions& opt,
                    std::FILE* log, hal::Syscalls* camera_sys) {
  RunReport report;
  install_stop_handlers();

  const config::RobotDescription& rd = setup.robot;
  hal::V4l2Camera camera(camera_sys ? *camera_sys : sys, camera_settings(rd));
  if (!camera.open()) {
    std::fprintf(log, "korevo-robot run: %s\n", camera.error().to_string().c_str());
    report.exit_code = 3;
    report.stopped_by = "camera";
    return report;
  }
  hal::KoreMotors motors(sys, motor_settings(rd));
  if (!motors.open()) {
    std::fprintf(log, "korevo-robot run: %s\n", motors.error().to_string().c_str());
    report.exit_code = 3;
    report.stopped_by = "motors";
    return report;
  }
  arm_fatal_motor_stop(motors.bus_fd(), rd.motors.left_address, rd.motors.right_address);
  TelemetryFile telemetry;
  Error err;
  if (!telemetry.open(opt.telemetry_path, opt.telemetry_capacity, setup.profile.cpu_hz, err)) {
    motors.stop();
    std::fprintf(log, "korevo-robot run: %s\n", err.to_string().c_str());
    report.exit_code = 3;
    report.stopped_by = "telemetry";
    return report;
  }

  GuardedMotors guarded(motors);
  RobotClock clock(sys);
  auto interpreter = std::make_unique<Interpreter>(setup.profile);  // its state registers start at zero
  controller::ControllerConfig cc;
  cc.limits = rd.drive_limits();
  cc.frame_timeout_us = opt.watchdog_us * 3 / 4;  // a silent camera is a fault before the watchdog's deadline
  controller::LocalEvaluator local(*interpreter);
  controller::Controller loop(hal::Board{camera, guarded, clock}, local, cc);
  const std::int64_t start_us = clock.now_us();
  const std::int64_t end_us = opt.seconds > 0 ? start_us + static_cast<std::int64_t>(opt.seconds * 1e6) : INT64_MAX;
  const std::int64_t error_check_us = 1'000'000;
  std::int64_t next_error_check = start_us + error_check_us;
  {
    Watchdog watchdog(guarded, opt.watchdog_us);
    while (!stop_requested() && clock.now_us() < end_us) {
      watchdog.beat();
      const controller::StepReport r = loop.step(program);
      hal::Odometry odo;
      guarded.read_odometry(odo);
      controller::TelemetryRecord rec{};
      rec.sequence = r.sequence;
      rec.status = static_cast<std::uint8_t>(r.status);
      rec.capture_us = r.capture_us;
      rec.start_us = r.start_us;
      rec.end_us = r.end_us;
      rec.program_cycles = r.program_cycles;
      rec.omega_q16 = r.command.omega;
      rec.v_q16 = r.command.v;
      rec.left_q16 = r.command.left;
      rec.right_q16 = r.command.right;
      rec.odometry_left = odo.left;
      rec.odometry_right = odo.right;
      for (int k = 0; k < kStateRegisters; ++k) rec.state_q16[k] = r.state.reg[k];
      rec.last_omega_q16 = r.state.last_omega;
      rec.last_v_q16 = r.state.last_v;
      telemetry.append(rec);
      ++report.steps;
      if (opt.on_step) opt.on_step(opt.context, report.steps);
      if (r.status == controller::StepStatus::CameraFault || r.status == controller::StepStatus::CameraTimeout)
        ++report.camera_faults;  // the controller stopped the motors; the camera reopens with back-off
      if (r.status == controller::StepStatus::MotorFault) {
        report.stopped_by = "motor fault: " + guarded.error().to_string();
        report.exit_code = 4;
        break;
      }
      if (clock.now_us() >= next_error_check) {  // any active error flag disables the motor: log, reset
        next_error_check += error_check_us;
        if (!guarded.check_errors()) {
          const hal::KoreMotorStats st = guarded.stats();
          std::fprintf(log, "korevo-robot run: motor error flags 0x%02X 0x%02X, reset\n", st.last_error_flags[0],
                       st.last_error_flags[1]);
        }
      }
    }
    report.watchdog_trips = watchdog.trips();
  }
  guarded.stop();
  arm_fatal_motor_stop(-1, 0, 0);
  if (report.stopped_by.empty())
    report.stopped_by = !stop_requested()          ? "time limit"
                        : stop_signal() == SIGTERM ? "SIGTERM"
                        : stop_signal() == SIGINT  ? "SIGINT"
                        : stop_signal() == SIGHUP  ? "SIGHUP"
                        : stop_signal() == SIGQUIT ? "SIGQUIT"
                                                   : "SIGTSTP";
  std::fprintf(log,
               "korevo-robot run: %llu steps, stopped by %s; camera: %u frames, %u dropped, %u faults, %u reopens; "
               "watchdog trips %u; motors stopped\n",
               static_cast<unsigned long long>(report.steps), report.stopped_by.c_str(), camera.stats().frames,
               camera.stats().dropped, report.camera_faults, camera.stats().reopens, report.watchdog_trips);
  return report;
}

}  // namespace korevo::robot
