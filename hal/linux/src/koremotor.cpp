#include "korevo/hal/koremotor.hpp"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace korevo::hal {

KoreMotors::KoreMotors(Syscalls& sys, const KoreMotorSettings& settings) : sys_(sys), settings_(settings) {
  if (settings_.retries < 1) settings_.retries = 1;
}

KoreMotors::~KoreMotors() {
  stop();
  close();
}

bool KoreMotors::transfer(int address, std::uint8_t* write, int write_len, std::uint8_t* read, int read_len) {
  if (fd_ < 0) return false;
  i2c_msg msgs[2]{};
  msgs[0].addr = static_cast<std::uint16_t>(address);
  msgs[0].flags = 0;
  msgs[0].len = static_cast<std::uint16_t>(write_len);
  msgs[0].buf = write;
  int n = 1;
  if (read_len > 0) {
    msgs[1].addr = static_cast<std::uint16_t>(address);
    msgs[1].flags = I2C_M_RD;
    msgs[1].len = static_cast<std::uint16_t>(read_len);
    msgs[1].buf = read;
    n = 2;
  }
  i2c_rdwr_ioctl_data data{msgs, static_cast<std::uint32_t>(n)};
  for (int attempt = 0; attempt < settings_.retries; ++attempt) {
    ++stats_.transfers;
    if (attempt > 0) ++stats_.retried;
    if (sys_.ioctl(fd_, I2C_RDWR, &data) == n) return true;
    if (errno == EINTR) --attempt;  // not a failure of the bus
  }
  ++stats_.failures;
  char what[96];
  std::snprintf(what, sizeof what, "I2C transfer with 0x%02X failed %d times (%s)", address, settings_.retries,
                std::strerror(errno));
  error_ = Error{settings_.device, 0, 0, what};
  return false;
}

bool KoreMotors::write_reg(int address, std::uint8_t reg, std::uint8_t value) {
  std::uint8_t b[2] = {reg, value};
  return transfer(address, b, 2, nullptr, 0);
}

bool KoreMotors::write_multi(int address, std::uint8_t reg, std::uint32_t value, int bytes) {
  // Most significant byte first, the lowest register last: the motor takes
  // the value when its lowest byte arrives.
  for (int k = bytes - 1; k >= 0; --k)
    if (!write_reg(address, static_cast<std::uint8_t>(reg + k), static_cast<std::uint8_t>(value >> (8 * k))))
      return false;
  return true;
}

bool KoreMotors::read_reg(int address, std::uint8_t reg, std::uint8_t& value) {
  std::uint8_t r = reg;
  return transfer(address, &r, 1, &value, 1);
}

bool KoreMotors::read_multi(int address, std::uint8_t reg, int bytes, std::uint32_t& value) {
  // Byte by byte, as the motor allows; a counter that moves meanwhile can
  // tear when a carry crosses bytes. Read the upper bytes, the low byte, the
  // upper bytes again: when both upper reads agree no carry crossed while the
  // low byte was read, and the value is one the register held.
  auto upper = [&](std::uint32_t& u) {
    u = 0;
    for (int k = 1; k < bytes; ++k) {
      std::uint8_t b = 0;
      if (!read_reg(address, static_cast<std::uint8_t>(reg + k), b)) return false;
      u |= static_cast<std::uint32_t>(b) << (8 * k);
    }
    return true;
  };
  for (int attempt = 0; attempt < 8; ++attempt) {
    std::uint32_t u1 = 0, u2 = 0;
    std::uint8_t low = 0;
    if (!upper(u1) || !read_reg(address, reg, low) || !upper(u2)) return false;
    if (u1 == u2) {
      value = u1 | low;
      return true;
    }
    ++stats_.torn_reads;
  }
  error_ = Error{settings_.device, 0, 0, "register reads never agreed (a value changing too fast)"};
  return false;
}

bool KoreMotors::start_up(int a) {
  using namespace kmot;
  return write_reg(a, kMode, kModeIdle) &&
         write_multi(a, kSampleTime, static_cast<std::uint32_t>(settings_.sample_time), 2) &&
         write_reg(a, kNearMargin, 6) && write_reg(a, kErrorFlags, 0) && write_reg(a, kBlockedTime, 10) &&
         write_multi(a, kSpeedKp, static_cast<std::uint32_t>(settings_.pid_kp), 2) &&
         write_multi(a, kSpeedKd, static_cast<std::uint32_t>(settings_.pid_kd), 2) &&
         write_multi(a, kSpeedKi, static_cast<std::uint32_t>(settings_.pid_ki), 2) &&
         write_reg(a, kMaxSpeed, static_cast<std::uint8_t>(settings_.profile_max_speed)) &&
         write_reg(a, kAcceleration, static_cast<std::uint8_t>(settings_.profile_acceleration)) &&
         write_multi(a, kSetPoint, 0, 4) && write_reg(a, kControlType, kSpeedWithProfile) &&
         write_reg(a, kMode, kModeNormal);
}

bool KoreMotors::open() {
  close();
  fd_ = sys_.open(settings_.device.c_str(), O_RDWR);
  if (fd_ < 0) {
    error_ = Error{settings_.device, 0, 0, std::string("cannot open: ") + std::strerror(errno)};
    return false;
  }
  const int addresses[2] = {settings_.left_address, settings_.right_address};
  for (int m = 0; m < 2; ++m) {
    std::uint8_t v = 0;
    if (!read_reg(addresses[m], kmot::kVersion, v)) {
      char what[96];
      std::snprintf(what, sizeof what, "no KoreMotor answers at 0x%02X (%s motor)", addresses[m],
                    m == 0 ? "left" : "right");
      error_ = Error{settings_.device, 0, 0, what};
      close();
      return false;
    }
    version_[m] = v;
  }
  for (int m = 0; m < 2; ++m)
    if (!start_up(addresses[m])) {
      stop();
      close();
      return false;
    }
  return true;
}

void KoreMotors::close() {
  if (fd_ >= 0) sys_.close(fd_);
  fd_ = -1;
}

std::int32_t KoreMotors::speed_units(std::int32_t mps_q16, bool invert) const {
  double units = std::round(mps_q16 / 65536.0 * settings_.units_per_mps);
  if (!std::isfinite(units)) units = 0;  // never full speed from a bad constant
  const double clamped = std::fmax(-2147483647.0, std::fmin(2147483647.0, units));
  return static_cast<std::int32_t>(invert ? -clamped : clamped);
}

bool KoreMotors::set_wheel_speeds(std::int32_t left_q16, std::int32_t right_q16) {
  const std::int32_t l = speed_units(left_q16, settings_.invert_left);
  const std::int32_t r = speed_units(right_q16, settings_.invert_right);
  if (write_multi(settings_.left_address, kmot::kSetPoint, static_cast<std::uint32_t>(l), 4) &&
      write_multi(settings_.right_address, kmot::kSetPoint, static_cast<std::uint32_t>(r), 4))
    return true;
  const Error why = error_;
  stop();
  error_ = why;
  return false;
}

void KoreMotors::stop() {
  if (fd_ < 0) return;
  // A zero set point, and the stop mode as well should the write not land.
  for (const int a : {settings_.left_address, settings_.right_address})
    if (!write_multi(a, kmot::kSetPoint, 0, 4)) write_reg(a, kmot::kMode, kmot::kModeStop);
}

bool KoreMotors::read_odometry(Odometry& out) {
  std::uint32_t l = 0, r = 0;
  if (!read_multi(settings_.left_address, kmot::kPosition, 4, l) ||
      !read_multi(settings_.right_address, kmot::kPosition, 4, r))
    return false;
  out.left = settings_.invert_left ? -static_cast<std::int32_t>(l) : static_cast<std::int32_t>(l);
  out.right = settings_.invert_right ? -static_cast<std::int32_t>(r) : static_cast<std::int32_t>(r);
  out.time_us = sys_.monotonic_us();
  return true;
}

bool KoreMotors::check_errors() {
  bool clear = true;
  const int addresses[2] = {settings_.left_address, settings_.right_address};
  for (int m = 0; m < 2; ++m) {
    std::uint8_t flags = 0;
    if (!read_reg(addresses[m], kmot::kErrorFlags, flags)) return false;
    stats_.last_error_flags[m] = flags;
    if (flags) {
      clear = false;
      write_reg(addresses[m], kmot::kErrorFlags, 0);  // any active flag disables control
    }
  }
  return clear;
}

void stop_motors_raw(int fd, int left_address, int right_address) {
  if (fd < 0) return;
  for (const int address : {left_address, right_address})
    for (int k = 3; k >= 0; --k) {
      std::uint8_t b[2] = {static_cast<std::uint8_t>(kmot::kSetPoint + k), 0};
      i2c_msg m{static_cast<std::uint16_t>(address), 0, 2, b};
      i2c_rdwr_ioctl_data d{&m, 1};
      ::ioctl(fd, I2C_RDWR, &d);  // the real call: no seam, no allocation
    }
}

}  // namespace korevo::hal
