#pragma once
// One wheel's KoreMotor in speed mode with its acceleration profile: the set
// point reaches the controller after the command latency, saturates at the
// wheel's top speed, and the wheel follows it as a first-order lag whose rate
// of change is limited by the profile's acceleration. Integrated at the
// physics step; nothing allocates.
#include <array>
#include <cstdint>

#include "korevo/config/config.hpp"

namespace korevo::desktop {

// Defaults: the robot description's (config/config.hpp holds them and their
// meanings; robot_model() fills these from a description).
struct MotorParameters {
  double lag_s = config::MotorDescription{}.lag_s;                          // speed loop's time constant
  double acceleration_mps2 = config::MotorDescription{}.acceleration_mps2;  // profile's acceleration limit
  double max_speed_mps = config::RobotDescription{}.max_wheel_speed_mps;    // saturation of set point and wheel
  double latency_s = config::MotorDescription{}.command_latency_ms / 1000;  // command to set point taking effect
};

class MotorModel {
 public:
  MotorModel(const MotorParameters& p, double step_s);

  // A new set point (m/s) written at robot time t_ns.
  void command(std::int64_t t_ns, double speed_mps);
  // Advances one physics step ending at t_ns; `gain` scales the wheel's
  // response (noise: 1 is the nominal motor).
  void step(std::int64_t t_ns, double gain = 1.0);

  double speed() const { return speed_; }
  double set_point() const { return target_; }

 private:
  struct Pending {
    std::int64_t effective_ns;
    double speed;
  };
  static constexpr int kPending = 64;  // commands in flight; more within one latency replace the newest

  MotorParameters p_;
  double alpha_, max_change_;
  std::int64_t latency_ns_;
  double speed_ = 0, target_ = 0;
  std::array<Pending, kPending> pending_{};
  int head_ = 0, count_ = 0;
};

}  // namespace korevo::desktop
