#include "korevo/desktop/simulation.hpp"

#include <algorithm>
#include <cmath>

#include "korevo/core/yuv420.hpp"

namespace korevo::desktop {
namespace {

std::int64_t to_ns(double s) { return std::llround(s * 1e9); }

// Random-stream purposes, derived from the run's seed.
enum Stream : std::uint64_t { kMotorStream = 1, kCameraStream = 2, kJitterStream = 3, kCameraSdStream = 4 };

}  // namespace

Pose random_start(Rng& rng, const WorldConfig& world) {
  Pose p;
  const double sd = world.start_sd_m, clamp = world.start_clamp_m;
  p.x = std::clamp(sd * gaussian(rng), -clamp, clamp);
  p.y = std::clamp(sd * gaussian(rng), -clamp, clamp);
  p.heading = -M_PI + 2 * M_PI * rng.unit();
  return p;
}

RobotModel robot_model(const config::RobotDescription& r) {
  RobotModel m;
  m.wheelbase_m = r.wheelbase_m;
  m.length_m = r.length_m;
  m.width_m = r.width_m;
  m.motors.lag_s = r.motors.lag_s;
  m.motors.acceleration_mps2 = r.motors.acceleration_mps2;
  m.motors.max_speed_mps = r.max_wheel_speed_mps;
  m.motors.latency_s = r.motors.command_latency_ms / 1000;
  m.counts_per_m = r.motors.counts_per_m;
  m.camera.width = r.camera.width;
  m.camera.height = r.camera.height;
  m.camera.height_m = r.camera.height_m;
  m.camera.tilt_deg = r.camera.tilt_deg;
  m.camera.hfov_deg = r.camera.hfov_deg;
  m.fps = r.camera.fps;
  m.camera_latency_s = r.camera.latency_ms / 1000;
  m.limits = r.drive_limits();
  return m;
}

Simulation::Simulation(const LineIndex& index, ViewCamera& camera, const RobotModel& robot, const ViewSettings& view,
                       const SimulationConfig& config, const Pose& start, std::uint64_t seed)
    : index_(index),
      camera_(camera),
      robot_(robot),
      view_(view),
      config_(config),
      step_ns_(to_ns(config.physics_step_s)),
      end_ns_(to_ns(config.seconds)),
      max_end_ns_(to_ns(std::max(config.seconds, config.max_seconds))),
      pose_(start),
      left_(robot.motors, config.physics_step_s),
      right_(robot.motors, config.physics_step_s),
      motor_rng_(Rng::derive(seed, kMotorStream)),
      camera_rng_(Rng::derive(seed, kCameraStream)),
      visited_(static_cast<std::size_t>(index.segments()), false) {
  stats_.segments = index.segments();
  const NoiseConfig& n = config.noise;
  gain_left_ = gain_right_ = config.motor_gain;
  if (n.enabled) {
    gain_left_ *= 1 + n.motor_gain_run_sd * gaussian(motor_rng_);
    gain_right_ *= 1 + n.motor_gain_run_sd * gaussian(motor_rng_);
    if (n.camera_sd_run_spread > 0) {  // a stream of its own: without a spread every draw stays as it was
      Rng sd_rng = Rng::derive(seed, kCameraSdStream);
      view_.camera_noise_sd *= 1 + n.camera_sd_run_spread * (2 * sd_rng.unit() - 1);
    }
  }
  if (config.record_trajectory)
    trajectory_.reserve(static_cast<std::size_t>(max_end_ns_ / std::max<std::int64_t>(step_ns_, 1)) + 2);
  captured_.fill(start);
}

void Simulation::physics_step() {
  time_ns_ += step_ns_;
  const double dt = config_.physics_step_s;
  double gl = gain_left_, gr = gain_right_;
  if (config_.noise.enabled && config_.noise.motor_gain_step_sd > 0) {
    gl *= 1 + config_.noise.motor_gain_step_sd * gaussian(motor_rng_);
    gr *= 1 + config_.noise.motor_gain_step_sd * gaussian(motor_rng_);
  }
  left_.step(time_ns_, gl);
  right_.step(time_ns_, gr);
  const double vl = left_.speed(), vr = right_.speed();
  const double v = (vl + vr) / 2, w = (vr - vl) / robot_.wheelbase_m;
  // Midpoint rule on the unicycle: exact for a constant turn to second order.
  const double mid = pose_.heading + w * dt / 2;
  pose_.x += v * dt * std::cos(mid);
  pose_.y += v * dt * std::sin(mid);
  pose_.heading = std::remainder(pose_.heading + w * dt, 2 * M_PI);
  wheel_left_m_ += vl * dt;
  wheel_right_m_ += vr * dt;
  stats_.distance_m += std::abs(v) * dt;
  ++stats_.steps;

  const LineDistance d = index_.nearest(pose_.x, pose_.y);
  const bool near = d.segment >= 0 && d.distance <= config_.visit_distance_m;
  if (near) {
    if (!visited_[static_cast<std::size_t>(d.segment)]) {
      visited_[static_cast<std::size_t>(d.segment)] = true;
      ++stats_.visited;
      if (config_.food_seconds_per_segment > 0)
        end_ns_ = std::min(max_end_ns_, end_ns_ + to_ns(config_.food_seconds_per_segment));
    }
    ++near_steps_;
    collinearity_sum_ += std::abs(std::cos(pose_.heading) * d.tangent_x + std::sin(pose_.heading) * d.tangent_y);
  }
  if (config_.record_trajectory && trajectory_.size() < trajectory_.capacity())
    trajectory_.push_back({static_cast<double>(time_ns_) * 1e-9, pose_.x, pose_.y, pose_.heading, vl, vr, d.segment,
                           d.segment >= 0 ? d.distance : -1.0});
}

void Simulation::advance_to(std::int64_t t_ns) {
  if (t_ns > requested_ns_) requested_ns_ = t_ns;
  while (time_ns_ < end_ns_ && time_ns_ + step_ns_ <= requested_ns_) physics_step();
}

void Simulation::capture(std::uint32_t sequence) {
  Pose p = pose_;
  const NoiseConfig& n = config_.noise;
  if (n.enabled && (n.pose_jitter_m > 0 || n.heading_jitter_deg > 0)) {
    Rng rng = Rng::derive(camera_rng_.state()[0], kJitterStream, sequence);
    p.x += n.pose_jitter_m * gaussian(rng);
    p.y += n.pose_jitter_m * gaussian(rng);
    p.heading += n.heading_jitter_deg * M_PI / 180 * gaussian(rng);
  }
  captured_[sequence % kCaptureHistory] = p;
  ++stats_.frames_captured;
}

void Simulation::render(std::uint32_t sequence, std::uint8_t* yuv) {
  ++stats_.frames_used;
  if (!draw_frames_) return;
  camera_.render_yuv420(captured_[sequence % kCaptureHistory], view_, yuv);
  if (!config_.noise.enabled || view_.camera_noise_sd <= 0) return;
  // Triangular noise from two uniform bytes: a + b - 255 has sd 255 / sqrt(6).
  // The frame's own stream, so a frame's noise does not depend on which
  // frames the program skipped.
  Rng rng = Rng::derive(camera_rng_.state()[0], kCameraStream, sequence);
  const int scale_q8 = static_cast<int>(std::lround(view_.camera_noise_sd / (255.0 / std::sqrt(6.0)) * 256));
  add_camera_noise(yuv, robot_.camera.width * robot_.camera.height, scale_q8, rng);
}

void Simulation::command_wheels(std::int32_t left_q16, std::int32_t right_q16) {
  command_wheels_mps(left_q16 / 65536.0, right_q16 / 65536.0);
}

void Simulation::command_wheels_mps(double left, double right) {
  left_.command(requested_ns_, left);
  right_.command(requested_ns_, right);
}

hal::Odometry Simulation::odometry() {
  hal::Odometry o;
  o.left = static_cast<std::int32_t>(std::llround(wheel_left_m_ * robot_.counts_per_m));
  o.right = static_cast<std::int32_t>(std::llround(wheel_right_m_ * robot_.counts_per_m));
  o.time_us = requested_ns_ / 1000;
  return o;
}

RunResult Simulation::result() const {
  RunResult r = stats_;
  r.fitness = r.segments > 0 ? static_cast<double>(r.visited) / r.segments : 0.0;
  r.seconds = static_cast<double>(time_ns_) * 1e-9;
  r.time_near_s = near_steps_ * config_.physics_step_s;
  r.collinearity = near_steps_ > 0 ? collinearity_sum_ / near_steps_ : 0.0;
  return r;
}

}  // namespace korevo::desktop
