#pragma once
// One simulated run: the robot's dynamics (two KoreMotor wheels, differential
// drive) integrated at a fixed physics step in a world, the camera's shutter
// and rendering, Jakobi's noise envelope, and the paper's fitness (section
// 3.2): the fraction of the line's segments visited. The simulation is the
// world behind hal::SimulatedBoard; the controller loop that drives it is the
// robot's own (korevo::controller::Controller).
#include <array>
#include <cstdint>
#include <vector>

#include "korevo/config/config.hpp"
#include "korevo/core/random.hpp"
#include "korevo/desktop/line_index.hpp"
#include "korevo/desktop/motor_model.hpp"
#include "korevo/desktop/view_camera.hpp"
#include "korevo/hal/simulated_world.hpp"

namespace korevo::desktop {

// Jakobi's envelope: vary what the controller must not rely on, a little, on
// every trial. Deterministic from the run's seed.
struct NoiseConfig {
  bool enabled = false;
  double motor_gain_run_sd = 0.05;   // per run and wheel: the wheel's gain is 1 + N(0, sd)
  double motor_gain_step_sd = 0.02;  // per physics step and wheel, on top
  // camera noise: the world's (ViewSettings::camera_noise_sd), triangular,
  // scaled for each run by a factor drawn uniformly in [1 - spread, 1 + spread]
  // (0: the world's every run; 1: anywhere from none to twice), so that a
  // controller cannot come to lean on the noise being there (Jakobi's
  // envelope varies what the robot must not depend on)
  double camera_sd_run_spread = 0.0;
  double pose_jitter_m = 0.002;     // per frame: the camera's position, sd on each axis
  double heading_jitter_deg = 0.5;  // per frame: the camera's heading, sd
};

struct SimulationConfig {
  double seconds = 20.0;           // test time of a run (the paper's 20 s)
  double physics_step_s = 0.002;   // fixed integration step (at most 5 ms)
  double visit_distance_m = 0.10;  // a segment counts when the robot is this close to it
  // The paper's proposed "food" variant: each newly visited segment adds this
  // much time to the run (0: off), up to max_seconds.
  double food_seconds_per_segment = 0.0;
  double max_seconds = 120.0;
  NoiseConfig noise;
  // Both wheels run at this multiple of their set point: a miscalibrated
  // units_per_mps, as the assessment's transfer column tries.
  double motor_gain = 1.0;
  bool record_trajectory = false;  // keep the pose at every physics step
};

// The robot as the simulator needs it, from the robot description, which
// holds every default and its meaning (RobotModel{} equals
// robot_model(config::RobotDescription{}), tested). The drive limits travel
// with it, so a run's physics and its controller's equation 3 come from one
// robot.
struct RobotModel {
  double wheelbase_m = config::RobotDescription{}.wheelbase_m;
  double length_m = config::RobotDescription{}.length_m, width_m = config::RobotDescription{}.width_m;
  MotorParameters motors;
  double counts_per_m = config::MotorDescription{}.counts_per_m;
  CameraGeometry camera;
  int fps = config::CameraDescription{}.fps;
  double camera_latency_s = config::CameraDescription{}.latency_ms / 1000;
  DriveLimits limits = config::RobotDescription{}.drive_limits();  // Q16.16, for the controller
};
RobotModel robot_model(const config::RobotDescription& robot);

struct TrajectoryPoint {
  double t, x, y, heading, left_mps, right_mps;
  int segment;      // nearest segment within reach, or -1
  double distance;  // to the line, when within reach
};

struct RunResult {
  int visited = 0;  // segments visited
  int segments = 0;
  double fitness = 0;       // phi = visited / segments
  double seconds = 0;       // robot time simulated
  double distance_m = 0;    // path length of the robot's centre
  double time_near_s = 0;   // time within visit_distance of the line
  double collinearity = 0;  // mean |cos| between heading and line while near it (0 if never)
  std::uint32_t frames_captured = 0, frames_used = 0, steps = 0;
};

class Simulation final : public hal::SimulatedWorld {
 public:
  Simulation(const LineIndex& index, ViewCamera& camera, const RobotModel& robot, const ViewSettings& view,
             const SimulationConfig& config, const Pose& start, std::uint64_t seed);

  // hal::SimulatedWorld
  void advance_to(std::int64_t t_ns) override;
  void capture(std::uint32_t sequence) override;
  void render(std::uint32_t sequence, std::uint8_t* yuv420) override;
  void command_wheels(std::int32_t left_q16, std::int32_t right_q16) override;
  hal::Odometry odometry() override;

  // Off: frames are captured and counted but not drawn (the buffer keeps
  // what it held), for a program that never reads IMAGE (reads_image): its
  // run is the same either way, and the camera's time is saved. Each
  // frame's noise has its own stream, so nothing later depends on it.
  void draw_frames(bool on) { draw_frames_ = on; }
  // On: the run ends once every segment is visited, when nothing left in it
  // can change the share of segments visited (nor, with food, the time it
  // earns). For a fitness of visited segments alone: the time near the line,
  // collinearity, distance and frames of the rest of the run are not counted.
  void stop_when_complete(bool on) { stop_when_complete_ = on; }

  // Commands in m/s (the oracle's way in).
  void command_wheels_mps(double left, double right);

  // The run ends here; with food, later as segments are found.
  std::int64_t end_ns() const { return end_ns_; }
  bool finished() const { return time_ns_ >= end_ns_ || (stop_when_complete_ && stats_.visited >= stats_.segments); }
  std::int64_t time_ns() const { return time_ns_; }
  const Pose& pose() const { return pose_; }
  const RobotModel& robot() const { return robot_; }
  const LineIndex& index() const { return index_; }
  RunResult result() const;
  const std::vector<TrajectoryPoint>& trajectory() const { return trajectory_; }
  const std::vector<bool>& visited() const { return visited_; }

 private:
  void physics_step();

  const LineIndex& index_;
  ViewCamera& camera_;
  RobotModel robot_;
  ViewSettings view_;
  SimulationConfig config_;
  std::int64_t step_ns_, time_ns_ = 0, requested_ns_ = 0, end_ns_, max_end_ns_;
  Pose pose_;
  MotorModel left_, right_;
  double gain_left_ = 1, gain_right_ = 1;
  double wheel_left_m_ = 0, wheel_right_m_ = 0;
  Rng motor_rng_, camera_rng_;  // camera_rng_ only seeds each frame's own stream
  std::array<Pose, hal::SimulatedWorld::kCaptureHistory> captured_{};
  std::vector<bool> visited_;
  RunResult stats_;
  bool draw_frames_ = true;
  bool stop_when_complete_ = false;
  double collinearity_sum_ = 0;
  std::uint32_t near_steps_ = 0;
  std::vector<TrajectoryPoint> trajectory_;
};

// A start "mostly around the centre" (section 4): each coordinate normal
// with the world's start.sd_m (0.3 m), clamped to start.clamp_m (0.75 m), and
// a uniform heading.
Pose random_start(Rng& rng, const WorldConfig& world);

// The camera's noise on a frame's luma: pixel i gets the triangular deviate
// t = a + b - 255 from bytes 2i and 2i + 1 (little-endian) of the stream,
// four pixels a draw, scaled by scale_q8 / 256 (rounded half away from zero)
// and clamped to video range 16..235. With AVX2 the draws are made in four
// lanes from jumped states and the pixels 16 at a time
// (desktop/src/camera_noise.cpp); the test holds it to this definition.
void add_camera_noise(std::uint8_t* luma, int pixels, int scale_q8, Rng& rng);

}  // namespace korevo::desktop
