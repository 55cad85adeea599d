#pragma once
// Both wheels' KoreMotor controllers through Linux i2c-dev (I2C_RDWR
// transfers). open() probes both addresses, reads the firmware versions and
// runs the start-up sequence (idle, sample time, PID, speed profile, error
// reset, speed control with profile); then each control tick writes only the
// set-point bytes. Multi-byte registers are written most significant byte
// first, the lowest register last (as libkorebot does); reads are byte by
// byte and not atomic (the torn-read hazard), so a counter is read upper
// bytes, low byte, upper bytes, and kept only when the two upper reads agree. A failed
// transfer is retried a bounded number of times; then both motors are
// stopped and the failure reported. Error flags are read, kept and reset.
#include <cstdint>
#include <string>

#include "korevo/core/error.hpp"
#include "korevo/hal/motors.hpp"
#include "korevo/hal/syscalls.hpp"

namespace korevo::hal {

// The registers the driver uses (kmot.h).
namespace kmot {
inline constexpr std::uint8_t kVersion = 0x00, kMode = 0x28, kControlType = 0x2C, kErrorFlags = 0x2D, kSetPoint = 0x2F,
                              kPosition = 0x34, kSpeedKp = 0x3E, kSpeedKd = 0x40, kSpeedKi = 0x42, kSampleTime = 0x44,
                              kBlockedTime = 0x46, kAcceleration = 0x52, kNearMargin = 0x60, kMaxSpeed = 0x6D;
inline constexpr std::uint8_t kModeIdle = 0, kModeNormal = 1, kModeStop = 2;
inline constexpr std::uint8_t kSpeedWithProfile = 4;
}  // namespace kmot

// What the driver is told; the values come from the robot description
// (config::MotorDescription, which holds their defaults and meanings, by
// korevo::robot::motor_settings), so only the driver's own retry count has a
// default here.
struct KoreMotorSettings {
  std::string device;
  int left_address = 0, right_address = 0;
  bool invert_left = false, invert_right = false;
  double units_per_mps = 0;  // speed units per m/s
  int pid_kp = 0, pid_kd = 0, pid_ki = 0;
  int sample_time = 0;
  int profile_max_speed = 0, profile_acceleration = 0;
  int retries = 3;  // attempts of a transfer before giving up
};

struct KoreMotorStats {
  std::uint32_t transfers = 0, retried = 0, failures = 0, torn_reads = 0;
  std::uint8_t last_error_flags[2] = {0, 0};  // left, right, as last read before reset
};

class KoreMotors final : public Motors {
 public:
  KoreMotors(Syscalls& sys, const KoreMotorSettings& settings);
  ~KoreMotors() override;
  KoreMotors(const KoreMotors&) = delete;
  KoreMotors& operator=(const KoreMotors&) = delete;

  bool open();  // false with error() set; the motors are left idle
  void close();

  bool set_wheel_speeds(std::int32_t left_q16, std::int32_t right_q16) override;
  void stop() override;
  bool read_odometry(Odometry& out) override;

  // Reads both error flag registers, keeps them in stats() and resets them.
  // True when both were clear.
  bool check_errors();

  const Error& error() const { return error_; }  // file: the device
  // The bus, for an emergency stop from a signal handler (stop_motors_raw).
  int bus_fd() const { return fd_; }
  const KoreMotorStats& stats() const { return stats_; }
  int version(int motor) const { return version_[motor]; }  // high nibble version, low revision
  // Speed units of a wheel speed (m/s, Q16.16), inversion applied.
  std::int32_t speed_units(std::int32_t mps_q16, bool invert) const;

 private:
  bool write_reg(int address, std::uint8_t reg, std::uint8_t value);
  bool write_multi(int address, std::uint8_t reg, std::uint32_t value, int bytes);
  bool read_reg(int address, std::uint8_t reg, std::uint8_t& value);
  bool read_multi(int address, std::uint8_t reg, int bytes, std::uint32_t& value);
  bool transfer(int address, std::uint8_t* write, int write_len, std::uint8_t* read, int read_len);
  bool start_up(int address);

  Syscalls& sys_;
  KoreMotorSettings settings_;
  int fd_ = -1;
  int version_[2] = {-1, -1};
  Error error_;
  KoreMotorStats stats_;
};

// Writes a zero set point to both motors with raw ioctls and nothing else:
// async-signal-safe, for a fatal signal's handler.
void stop_motors_raw(int bus_fd, int left_address, int right_address);

}  // namespace korevo::hal
