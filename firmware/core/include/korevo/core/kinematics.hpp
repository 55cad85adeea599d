#pragma once
// Equation 3 of the seed paper: the root's (omega, V) to wheel speeds,
//   v_l = V - omega B / 2,   v_r = V + omega B / 2,
// in Q16.16 (rad/s, m/s, m), after clamping to the robot's limits.
#include "korevo/core/fixed.hpp"

namespace korevo {

struct DriveLimits {
  Fixed wheelbase = 0;          // B, m
  Fixed max_forward_speed = 0;  // |V| limit, m/s
  Fixed max_angular_speed = 0;  // |omega| limit, rad/s
  Fixed max_wheel_speed = 0;    // |v_l|, |v_r| limit, m/s
};

struct DriveCommand {
  Fixed omega = 0, v = 0;     // after clamping
  Fixed left = 0, right = 0;  // wheel speeds, m/s
};

constexpr Fixed clamp_fixed(Fixed x, Fixed limit) { return x > limit ? limit : x < -limit ? -limit : x; }

constexpr DriveCommand drive_command(Fixed omega, Fixed v, const DriveLimits& lim) {
  DriveCommand c;
  c.omega = clamp_fixed(omega, lim.max_angular_speed);
  c.v = clamp_fixed(v, lim.max_forward_speed);
  const Fixed half_turn = fixed_mul(c.omega, lim.wheelbase / 2);
  c.left = clamp_fixed(fixed_sub(c.v, half_turn), lim.max_wheel_speed);
  c.right = clamp_fixed(fixed_add(c.v, half_turn), lim.max_wheel_speed);
  return c;
}

}  // namespace korevo
