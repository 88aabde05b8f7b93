#include "sim_host/plant/sensors/sensor_suite.hpp"

#include <cmath>

#include "sim_host/plant/kinematics/euler_kinematics.hpp"

namespace dp::plant {

SensorSuite::Channel SensorSuite::make_channel(double rate_hz, std::uint64_t seed,
                                               std::uint64_t salt) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(salt)};
  return Channel{1.0 / rate_hz, 0.0, std::mt19937_64(seq)};
}

SensorSuite::SensorSuite(const SensorSuiteConfig& c, std::uint64_t seed) : config_(c) {
  for (std::size_t k = 0; k < c.gnss.size(); ++k) {
    gnss_.push_back(make_channel(c.gnss[k].rate_hz, seed, 100 + k));
  }
  for (std::size_t k = 0; k < c.gyro.size(); ++k) {
    gyro_.push_back(make_channel(c.gyro[k].rate_hz, seed, 200 + k));
  }
  if (c.rate_of_turn.present) {
    rot_ = make_channel(c.rate_of_turn.rate_hz, seed, 300);
  }
  for (std::size_t k = 0; k < c.mru.size(); ++k) {
    mru_.push_back(make_channel(c.mru[k].rate_hz, seed, 400 + k));
  }
  if (c.anemometer.present) {
    anemometer_ = make_channel(c.anemometer.rate_hz, seed, 500);
  }
}

void SensorSuite::sample(double t, const Vector6& eta, const Vector6& nu, const WindField& wind,
                         SensorSamples& out) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const Vector3 rpy = eta.tail<3>();
  Matrix3 r;
  bool have_r = false;
  auto rot = [&]() -> const Matrix3& {
    if (!have_r) {
      r = rotation_zyx(rpy);
      have_r = true;
    }
    return r;
  };
  for (std::size_t k = 0; k < gnss_.size(); ++k) {
    auto& ch = gnss_[k];
    if (!ch.due(t)) {
      continue;
    }
    ch.advance(t);
    const auto& g = config_.gnss[k];
    const Vector3 p = eta.head<3>() + rot() * g.lever_arm_m;
    const double north = p[0] + g.bias_north_m + g.noise_std_m * n01(ch.rng);
    const double east = p[1] + g.bias_east_m + g.noise_std_m * n01(ch.rng);
    const LatLon ll = flat_earth_to_geodetic(config_.datum, north, east);
    out.gnss.push_back({t, static_cast<int>(k), ll.latitude_deg, ll.longitude_deg});
  }
  for (std::size_t k = 0; k < gyro_.size(); ++k) {
    auto& ch = gyro_[k];
    if (!ch.due(t)) {
      continue;
    }
    ch.advance(t);
    const auto& g = config_.gyro[k];
    out.gyro.push_back({t, static_cast<int>(k),
                        wrap_to_two_pi(eta[kYaw] + g.bias_rad + g.noise_std_rad * n01(ch.rng))});
  }
  if (config_.rate_of_turn.present && rot_.due(t)) {
    rot_.advance(t);
    const auto& c = config_.rate_of_turn;
    // psi_dot from T(Theta) (Fossen 2021, eq. 2.41), what a rate-of-turn indicator shows.
    const double psi_dot = (std::sin(eta[kRoll]) * nu[kPitch] + std::cos(eta[kRoll]) * nu[kYaw]) /
                           std::cos(eta[kPitch]);
    out.rate_of_turn.push_back({t, psi_dot + c.bias_rad_s + c.noise_std_rad_s * n01(rot_.rng)});
  }
  for (std::size_t k = 0; k < mru_.size(); ++k) {
    auto& ch = mru_[k];
    if (!ch.due(t)) {
      continue;
    }
    ch.advance(t);
    const auto& m = config_.mru[k];
    const double roll = eta[kRoll] + m.roll_bias_rad + m.noise_std_rad * n01(ch.rng);
    const double pitch = eta[kPitch] + m.pitch_bias_rad + m.noise_std_rad * n01(ch.rng);
    out.mru.push_back({t, static_cast<int>(k), roll, pitch});
  }
  if (config_.anemometer.present && anemometer_.due(t)) {
    anemometer_.advance(t);
    const auto& a = config_.anemometer;
    // Apparent wind = air velocity minus the masthead's velocity (v + w x r), in body axes.
    const Vector3 mast_body = nu.head<3>() + nu.tail<3>().cross(a.position_m);
    const double height = -(eta[kHeave] + (rot() * a.position_m)[2]);
    const Vector3 air_body = rot().transpose() * wind.velocity_ned(t, height) - mast_body;
    const double speed = std::hypot(air_body[0], air_body[1]);
    const double from = std::atan2(-air_body[1], -air_body[0]);
    out.anemometer.push_back({t,
                              std::max(0.0, speed + a.speed_noise_std_m_s * n01(anemometer_.rng)),
                              wrap_to_two_pi(from + a.angle_noise_std_rad * n01(anemometer_.rng))});
  }
}

}  // namespace dp::plant
