#include "korevo/desktop/motor_model.hpp"

#include <algorithm>
#include <cmath>

namespace korevo::desktop {

MotorModel::MotorModel(const MotorParameters& p, double step_s)
    : p_(p),
      // Exact discretisation of the lag for a constant set point over a step.
      alpha_(p.lag_s > 0 ? 1 - std::exp(-step_s / p.lag_s) : 1.0),
      max_change_(p.acceleration_mps2 > 0 ? p.acceleration_mps2 * step_s : 1e300),
      latency_ns_(std::llround(p.latency_s * 1e9)) {}

void MotorModel::command(std::int64_t t_ns, double speed_mps) {
  const Pending c{t_ns + latency_ns_, std::clamp(speed_mps, -p_.max_speed_mps, p_.max_speed_mps)};
  if (count_ == kPending) {  // a flood within one latency: the newest wins
    pending_[(head_ + count_ - 1) % kPending] = c;
    return;
  }
  pending_[(head_ + count_) % kPending] = c;
  ++count_;
}

void MotorModel::step(std::int64_t t_ns, double gain) {
  while (count_ > 0 && pending_[head_].effective_ns <= t_ns) {
    target_ = pending_[head_].speed;
    head_ = (head_ + 1) % kPending;
    --count_;
  }
  const double change = std::clamp((gain * target_ - speed_) * alpha_, -max_change_, max_change_);
  speed_ = std::clamp(speed_ + change, -p_.max_speed_mps, p_.max_speed_mps);
}

}  // namespace korevo::desktop
