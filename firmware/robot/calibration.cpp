#include "calibration.hpp"

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "korevo/calibration/camera_like_frame.hpp"
#include "korevo/calibration/plan.hpp"
#include "korevo/controller/controller.hpp"
#include "korevo/core/interpreter.hpp"
#include "korevo/core/program_text.hpp"
#include "monotonic_clock.hpp"
#include "robot_run.hpp"

namespace korevo::robot {
namespace {

using calibration::SampleKind;
using calibration::TimingSample;

// Times `work` (one repetition) often enough for `least_ns`: the count
// doubles until a timing lasts that long, which holds on a coarse clock
// too. Returns the repetitions and their total time.
template <class Work>
void time_repeated(std::int64_t least_ns, Work&& work, std::int64_t& reps, std::int64_t& total_ns) {
  work();  // warm the caches and the branch predictor
  for (reps = 1;; reps *= 2) {
    const std::int64_t t0 = monotonic_ns();
    for (std::int64_t k = 0; k < reps; ++k) work();
    total_ns = monotonic_ns() - t0;
    if (total_ns >= least_ns || reps >= (std::int64_t{1} << 24) || stop_requested()) return;
  }
}

// A camera whose frame is always ready, motors that do nothing and the
// wall clock: the controller loop's own work, without waiting on devices.
class ReadyCamera final : public hal::Camera {
 public:
  ReadyCamera(const std::vector<std::uint8_t>& yuv, int w, int h) : yuv_(yuv), w_(w), h_(h) {}
  hal::CameraStatus next_frame(std::int64_t, hal::Frame& f) override {
    f = hal::Frame{yuv_.data(), yuv_.size(), w_, h_, w_, 0, ++sequence_};
    return hal::CameraStatus::Ok;
  }

 private:
  const std::vector<std::uint8_t>& yuv_;
  int w_, h_;
  std::uint32_t sequence_ = 0;
};
class IdleMotors final : public hal::Motors {
 public:
  bool set_wheel_speeds(std::int32_t, std::int32_t) override { return true; }
  void stop() override {}
  bool read_odometry(hal::Odometry&) override { return true; }
};
class WallClock final : public hal::Clock {
 public:
  std::int64_t now_us() override { return monotonic_ns() / 1000; }
  void elapse(std::int64_t, std::int32_t) override {}
};

}  // namespace

bool measure_timing(const CostProfile& profile, const TimingOptions& o, hal::KoreMotors* motors,
                    calibration::TimingSamples& out, std::FILE* log) {
  timespec res{};
  clock_getres(CLOCK_MONOTONIC, &res);
  out.cpu_hz = profile.cpu_hz;
  out.clock_resolution_ns = std::int64_t{res.tv_sec} * 1'000'000'000 + res.tv_nsec;
  const std::int64_t least = std::max<std::int64_t>(o.sample_ns, 20 * out.clock_resolution_ns);
  auto interp = std::make_unique<Interpreter>(profile);
  auto program = std::make_unique<Program>();
  const int sizes[3][2] = {{o.width, o.height},
                           {std::max(1, o.width / 2), std::max(1, o.height / 2)},
                           {std::max(1, o.width / 4), std::max(1, o.height / 4)}};
  // Every distinct program: the plans' programs and their baselines.
  std::vector<std::pair<std::string, bool>> programs;  // expression, per pixel
  for (const calibration::CostPlan& p : calibration::cost_plans())
    for (const std::string& text : {p.with, p.without}) {
      if (text.empty()) continue;
      auto it = std::find_if(programs.begin(), programs.end(), [&](const auto& x) { return x.first == text; });
      if (it == programs.end())
        programs.emplace_back(text, p.per_pixel);
      else
        it->second = it->second || p.per_pixel;
    }
  std::size_t done = 0;
  for (const auto& [text, per_pixel] : programs) {
    Error le;
    if (!parse_expression(text, *program, le, "plan")) {
      std::fprintf(log, "korevo-robot calibrate: internal program %s: %s\n", text.c_str(), le.to_string().c_str());
      return false;
    }
    for (int s = 0; s < (per_pixel ? 3 : 1); ++s) {
      const int w = sizes[s][0], h = sizes[s][1];
      const std::vector<std::uint8_t> img = calibration::camera_like_frame(w, h, 12345);
      interp->set_image(img.data(), w, h, w);
      TimingSample x{SampleKind::Program, w, h, 0, 0, {}, text};
      interp->run(*program, &x.counts.ops);
      for (int k = 0; k < o.samples_per_case && !stop_requested(); ++k) {
        time_repeated(
            least, [&] { interp->run(*program); }, x.reps, x.total_ns);
        out.samples.push_back(x);
      }
    }
    if (stop_requested()) {
      std::fprintf(log, "korevo-robot calibrate: stopped\n");
      return false;
    }
    if (isatty(fileno(log))) std::fprintf(log, "\rkorevo-robot calibrate: programs %zu/%zu", ++done, programs.size());
    std::fflush(log);
  }
  std::fprintf(log, "%skorevo-robot calibrate: %zu programs timed\n", isatty(fileno(log)) ? "\n" : "", programs.size());
  for (const auto& size : sizes) {
    const int w = size[0], h = size[1];
    const std::vector<std::uint8_t> img = calibration::camera_like_frame(w, h, 777);
    TimingSample x{SampleKind::Readout, w, h, 0, 0, {}, "set_image"};
    x.counts.readout_calls = 1;
    x.counts.readout_pixels = std::int64_t{w} * h;
    for (int k = 0; k < o.samples_per_case; ++k) {
      time_repeated(
          least, [&] { interp->set_image(img.data(), w, h, w); }, x.reps, x.total_ns);
      out.samples.push_back(x);
    }
  }
  {  // The controller loop around the baseline program, on a ready YUV420 frame.
    const int w = o.width & ~1, h = o.height & ~1;
    std::vector<std::uint8_t> yuv = calibration::camera_like_frame(w, h, 99);
    yuv.resize(static_cast<std::size_t>(w) * h * 3 / 2, 128);
    ReadyCamera camera(yuv, w, h);
    IdleMotors idle;
    WallClock clock;
    controller::LocalEvaluator local(*interp);
    controller::Controller loop(hal::Board{camera, idle, clock}, local, controller::ControllerConfig{});
    const std::string text = "(ROOT (MMEAN IMAGE) 0)";
    Error le;
    parse_expression(text, *program, le);
    TimingSample x{SampleKind::Loop, w, h, 0, 0, {}, "controller step: " + text};
    interp->set_image(yuv.data(), w, h, w);
    interp->run(*program, &x.counts.ops);
    x.counts.readout_calls = 1;
    x.counts.readout_pixels = std::int64_t{w} * h;
    x.counts.loop_calls = 1;
    for (int k = 0; k < o.samples_per_case; ++k) {
      time_repeated(
          least, [&] { loop.step(*program); }, x.reps, x.total_ns);
      out.samples.push_back(x);
    }
  }
  if (motors) {
    TimingSample x{SampleKind::Motor, 0, 0, 0, 0, {}, "set points of both motors (0 m/s)"};
    bool ok = true;
    for (int k = 0; k < o.samples_per_case && ok; ++k) {
      time_repeated(
          std::min<std::int64_t>(least, 200'000'000), [&] { ok = ok && motors->set_wheel_speeds(0, 0); }, x.reps,
          x.total_ns);
      if (ok) out.samples.push_back(x);
    }
    motors->stop();
    if (!ok)
      std::fprintf(log, "korevo-robot calibrate: motor set points failed: %s\n", motors->error().to_string().c_str());
  }
  return true;
}

bool calibrate_motors(hal::Syscalls& sys, hal::KoreMotors& motors, const config::RobotDescription& robot,
                      const MotorCalibrationOptions& o, calibration::MotorSamples& out, Error& err) {
  out = calibration::MotorSamples{};
  out.units_per_mps = robot.motors.units_per_mps;
  out.counts_per_m = robot.motors.counts_per_m;
  const std::int64_t t0 = sys.monotonic_us();
  std::int64_t next = t0;
  // Holds a set point for `seconds` of the clock (however long the reads
  // take), reading the registers every period; a late read is not caught up.
  auto hold = [&](double mps, double seconds) {
    const auto q = static_cast<std::int32_t>(
        std::lround(std::clamp(mps, -robot.max_wheel_speed_mps, robot.max_wheel_speed_mps) * 65536));
    if (stop_requested()) {
      err = Error{"", 0, 0, "stopped by a signal"};
      return false;
    }  // never a new set point after a stop
    if (!motors.set_wheel_speeds(q, q)) {
      err = Error{"", 0, 0, "set point: " + motors.error().to_string()};
      return false;
    }
    const std::int64_t end = sys.monotonic_us() + static_cast<std::int64_t>(seconds * 1e6);
    for (;;) {
      if (stop_requested()) {
        err = Error{"", 0, 0, "stopped by a signal"};
        return false;
      }
      const std::int64_t now = sys.monotonic_us();
      if (now >= end) return true;
      if (now < next) sys.sleep_us(std::min(next, end) - now);
      hal::Odometry od;
      if (!motors.read_odometry(od)) {
        err = Error{"", 0, 0, "position registers: " + motors.error().to_string()};
        return false;
      }
      const std::int64_t t = sys.monotonic_us();
      if (out.samples.empty() || t - t0 > out.samples.back().t_us)
        out.samples.push_back({t - t0, q, q, od.left, od.right});
      next = std::max(next + o.period_us, t);
    }
  };
  bool ok = true;
  for (const double s : o.steps_mps) {
    ok = hold(s, o.hold_s) && hold(0, o.rest_s);
    if (!ok) break;
  }
  motors.stop();
  return ok;
}

}  // namespace korevo::robot
