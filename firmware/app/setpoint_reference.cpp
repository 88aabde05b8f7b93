#include "firmware/app/setpoint_reference.hpp"

#include <cmath>

namespace dp::app {

namespace {
bool positive(double v) noexcept {
  return std::isfinite(v) && v > 0.0;
}
}  // namespace

Status SetpointReference::init(const SetpointConfig& cfg, double dt_s) noexcept {
  if (!positive(cfg.natural_frequency_rad_s) || !positive(cfg.damping) ||
      !positive(cfg.max_speed_m_s) || !positive(cfg.max_yaw_rate_rad_s) ||
      !positive(cfg.max_distance_m) || !positive(dt_s)) {
    return Status::kInvalidArgument;
  }
  // Explicit Euler on the third-order model is stable for w dt well below 1.
  if (cfg.natural_frequency_rad_s * dt_s > 0.5) {
    return Status::kInvalidArgument;
  }
  cfg_ = cfg;
  dt_s_ = dt_s;
  reset(dp::Vector3::Zero());
  return Status::kOk;
}

void SetpointReference::reset(const dp::Vector3& eta) noexcept {
  pos_ = eta;
  target_ = eta;
  vel_.setZero();
  acc_.setZero();
}

const dp::Vector3& SetpointReference::step() noexcept {
  if (cfg_.raw_step) {
    pos_ = target_;
    vel_.setZero();
    acc_.setZero();
    return pos_;
  }
  const double w = cfg_.natural_frequency_rad_s;
  const double a = 2.0 * cfg_.damping + 1.0;
  dp::Vector3 err = target_ - pos_;
  err.z() = dp::wrap_to_pi(err.z());
  const dp::Vector3 jerk = w * w * w * err - a * w * acc_ - a * w * w * vel_;
  acc_ += dt_s_ * jerk;
  vel_ += dt_s_ * acc_;
  // Velocity saturation: horizontal speed and yaw rate.
  const double speed = std::hypot(vel_.x(), vel_.y());
  if (speed > cfg_.max_speed_m_s) {
    const double s = cfg_.max_speed_m_s / speed;
    vel_.x() *= s;
    vel_.y() *= s;
    acc_.x() = 0.0;
    acc_.y() = 0.0;
  }
  if (std::fabs(vel_.z()) > cfg_.max_yaw_rate_rad_s) {
    vel_.z() = std::copysign(cfg_.max_yaw_rate_rad_s, vel_.z());
    acc_.z() = 0.0;
  }
  pos_ += dt_s_ * vel_;
  pos_.z() = dp::wrap_to_pi(pos_.z());
  return pos_;
}

}  // namespace dp::app
