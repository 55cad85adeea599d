#pragma once
// The robot's description and cost profiles: TOML files read by the robot
// program and the desktop alike (toml++, header-only). Every key is known and
// typed: an unknown, missing or ill-typed key is an error that names the file,
// the key and the line. Formats: docs/configuration.md, docs/cost-profile.md.
#include <cstddef>
#include <string>

#include "korevo/core/cost_profile.hpp"
#include "korevo/core/error.hpp"
#include "korevo/core/kinematics.hpp"

namespace korevo::config {

// The robot description every command reads unless told otherwise: relative
// to the working directory, on the robot (next to korevo-robot) as on the
// desktop (the project's root).
inline constexpr const char* kDefaultRobotPath = "configs/korebot.toml";

// The most a configuration file (TOML: robot, profile, evolution, world) may hold.
inline constexpr std::size_t kMaxConfigBytes = 1u << 20;

struct CameraDescription {
  std::string device = "/dev/video0";
  int width = 160, height = 120;
  int fps = 30;
  double height_m = 0.10;                            // lens above the floor
  double tilt_deg = 12.0;                            // below the horizontal
  double hfov_deg = 50.0;                            // horizontal field of view
  double latency_ms = 33.0;                          // capture to delivery
  int exposure = -1, gain = -1, white_balance = -1;  // fixed controls; -1 leaves the driver's value
};

struct MotorDescription {
  std::string i2c_device = "/dev/i2c-0";
  int left_address = 0x0B, right_address = 0x0C;
  bool invert_left = false, invert_right = true;
  double units_per_mps = 144000.0;  // KoreMotor speed units per m/s (calibrate, see docs)
  double counts_per_m = 20000.0;    // position register counts per metre of wheel travel (calibrate)
  double lag_s = 0.05;              // speed loop's first-order time constant
  double acceleration_mps2 = 1.0;   // profile's acceleration limit
  double command_latency_ms = 2.0;  // set point written to motor response
  int pid_kp = 768, pid_kd = 0, pid_ki = 18;
  int sample_time = 1550;
  int current_limit = 500;
  int profile_max_speed = 30, profile_acceleration = 10;
};

struct RobotDescription {
  std::string name = "korebot";
  double wheelbase_m = 0.105;
  double length_m = 0.110, width_m = 0.125;
  double max_wheel_speed_mps = 0.30;
  double max_forward_speed_mps = 0.30;
  double max_angular_speed_radps = 5.7;
  std::string profile = "profiles/pxa255-estimated.toml";  // see profile_path()
  CameraDescription camera;
  MotorDescription motors;

  DriveLimits drive_limits() const;  // Q16.16 form for the evaluation path
};

bool load_robot(const std::string& path, RobotDescription& out, Error& err);
// The same from text already read (`name` for messages; the fuzz target's entry).
bool parse_robot(const std::string& text, const std::string& name, RobotDescription& out, Error& err);
// The profile a description names. A relative name is resolved against the
// project's root when the description sits in a configs/ folder (so
// configs/korebot.toml names profiles/...), else against its own folder.
std::string profile_path(const std::string& robot_path, const RobotDescription& robot);
// A file name written in the configuration file `from_file`: absolute as it
// is; relative to the project's root when `from_file` is in a configs/
// folder, else to `from_file`'s folder.
std::string resolve_path(const std::string& from_file, const std::string& name);

struct ProfileInfo {
  std::string kind;  // "estimated" or "measured"
  std::string description;
};
bool load_profile(const std::string& path, CostProfile& out, ProfileInfo& info, Error& err);
bool parse_profile(const std::string& text, const std::string& name, CostProfile& out, ProfileInfo& info, Error& err);
// TOML text of a profile, in the format load_profile reads. per-pixel costs are
// written in cycles (the file) and held in 1/256 cycles (CostTerm).
std::string format_profile(const CostProfile& p, const ProfileInfo& info);

// Fixed-point value of a configuration number, rounded to nearest.
Fixed to_fixed(double v);

}  // namespace korevo::config

namespace korevo::config {

// The robot description at `robot_path` and the cost profile it names (or
// `profile_override` when not empty), as every command loads them.
struct RobotSetup {
  RobotDescription robot;
  CostProfile profile;
  ProfileInfo profile_info;
  std::string robot_path;
  std::string profile_path;
};
bool load_setup(const std::string& robot_path, const std::string& profile_override, RobotSetup& out, Error& err);

}  // namespace korevo::config
