#include "sim_host/faults/fault_injector.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "firmware/math/angles.hpp"
#include "sim_host/plant/sensors/flat_earth.hpp"

namespace dp::faults {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

std::size_t sensor_count(const plant::SensorSuiteConfig& s, UnitKind kind) {
  switch (kind) {
    case UnitKind::kGnss:
      return s.gnss.size();
    case UnitKind::kGyro:
      return s.gyro.size();
    case UnitKind::kRateOfTurn:
      return s.rate_of_turn.present ? 1U : 0U;
    case UnitKind::kMru:
      return s.mru.size();
    case UnitKind::kWind:
      return s.anemometer.present ? 1U : 0U;
    case UnitKind::kThruster:
    case UnitKind::kSensorBus:
    case UnitKind::kControlBus:
      break;
  }
  return 0U;
}

// The configured white-noise standard deviation per channel, in the file's units.
std::array<double, 2> configured_std(const plant::SensorSuiteConfig& s, UnitKind kind,
                                     std::size_t index) {
  switch (kind) {
    case UnitKind::kGnss:
      return {s.gnss[index].noise_std_m, s.gnss[index].noise_std_m};
    case UnitKind::kGyro:
      return {s.gyro[index].noise_std_rad / kDegToRad, 0.0};
    case UnitKind::kRateOfTurn:
      return {s.rate_of_turn.noise_std_rad_s / kDegToRad, 0.0};
    case UnitKind::kMru:
      return {s.mru[index].noise_std_rad / kDegToRad, s.mru[index].noise_std_rad / kDegToRad};
    case UnitKind::kWind:
      return {s.anemometer.speed_noise_std_m_s, s.anemometer.angle_noise_std_rad / kDegToRad};
    case UnitKind::kThruster:
    case UnitKind::kSensorBus:
    case UnitKind::kControlBus:
      break;
  }
  return {0.0, 0.0};
}

plant::ThrusterFault plant_fault(FaultKind kind) {
  switch (kind) {
    case FaultKind::kStuck:
      return plant::ThrusterFault::kStuck;
    case FaultKind::kDriveOff:
      return plant::ThrusterFault::kDriveOff;
    case FaultKind::kAzimuthStuck:
      return plant::ThrusterFault::kAzimuthStuck;
    case FaultKind::kFeedbackLost:
      return plant::ThrusterFault::kFeedbackLoss;
    case FaultKind::kFeedbackFrozen:
      return plant::ThrusterFault::kFeedbackFrozen;
    default:
      return plant::ThrusterFault::kTrip;
  }
}

}  // namespace

FaultInjector::FaultInjector(const FaultTimeline& timeline, const plant::Plant& plant,
                             std::uint64_t seed)
    : timeline_(timeline), state_(timeline.faults.size()), rng_(seed) {
  const plant::SensorSuiteConfig& sensors = plant.config().sensors;
  for (std::size_t i = 0; i < timeline_.faults.size(); ++i) {
    const Fault& f = timeline_.faults[i];
    State& st = state_[i];
    const std::string who = (timeline_.file.empty() ? "" : timeline_.file + ": ") + f.label + ": ";
    if (is_bus(f.unit.kind)) {
      continue;  // on the real buses, not the plant (dp-plant-node's BusFaultInjector)
    }
    if (f.unit.kind == UnitKind::kThruster) {
      bool found = false;
      std::string ids;
      for (std::size_t k = 0; k < plant.thruster_count(); ++k) {
        const std::string& id = plant.thruster(k).spec().id;
        ids += (ids.empty() ? "" : ", ") + id;
        if (id == f.unit.thruster_id) {
          st.thruster = k;
          found = true;
        }
      }
      if (!found) {
        std::string why = who;
        why.append("the plant has no thruster \"").append(f.unit.thruster_id);
        why.append("\" (it has ").append(ids).append(")");
        throw std::invalid_argument(why);
      }
      if (f.kind == FaultKind::kAzimuthStuck &&
          plant.thruster(st.thruster).spec().type != plant::ThrusterType::kAzimuth) {
        throw std::invalid_argument(who + "\"" + f.unit.thruster_id +
                                    "\" is not an azimuth thruster");
      }
      continue;
    }
    const std::size_t n = sensor_count(sensors, f.unit.kind);
    if (n == 0U || (f.unit.index != Unit::kAll && f.unit.index >= n)) {
      throw std::invalid_argument(who + "the plant has " + std::to_string(n) + " " +
                                  to_string(f.unit.kind) + " sensor(s)");
    }
    if (f.kind == FaultKind::kNoise) {
      // One extra deviation per channel; with gnss_all the first receiver's (they match in
      // the shipped sensor files; a mismatch is refused rather than guessed).
      const std::size_t first = f.unit.index == Unit::kAll ? 0U : f.unit.index;
      const std::array<double, 2> sd = configured_std(sensors, f.unit.kind, first);
      if (f.unit.index == Unit::kAll) {
        for (std::size_t k = 1; k < n; ++k) {
          if (configured_std(sensors, f.unit.kind, k) != sd) {
            throw std::invalid_argument(who + "the sensors have different noise; give one each");
          }
        }
      }
      if (sd[0] <= 0.0 && sd[1] <= 0.0) {
        throw std::invalid_argument(who + "the sensor has no configured noise to multiply");
      }
      const double k = std::sqrt(f.noise_factor * f.noise_factor - 1.0);
      st.extra_std = {sd[0] * k, sd[1] * k};
    }
  }
}

void FaultInjector::note(double t_s, std::size_t i, bool started) {
  events_.push_back(FaultEvent{t_s, i, started});
}

void FaultInjector::apply_thrusters(double t_s, plant::Plant& plant) {
  for (std::size_t i = 0; i < timeline_.faults.size(); ++i) {
    const Fault& f = timeline_.faults[i];
    State& st = state_[i];
    if (f.unit.kind != UnitKind::kThruster) {
      continue;
    }
    if (!st.started && t_s >= f.start_s) {
      st.started = true;
      const plant::Thruster& th = plant.thruster(st.thruster);
      plant.set_thruster_fault(st.thruster, plant_fault(f.kind),
                               f.stuck_ratio * th.spec().max_forward_thrust_N);  // NaN: in place
      ++counters_.thruster_fault_changes;
      note(t_s, i, true);
    }
    if (st.started && !st.cleared && t_s >= f.end_s()) {
      st.cleared = true;
      plant.set_thruster_fault(st.thruster, plant::ThrusterFault::kNone);
      ++counters_.thruster_fault_changes;
      note(t_s, i, false);
    }
  }
}

bool FaultInjector::matches(const Fault& f, UnitKind kind, std::size_t index) const {
  return f.unit.kind == kind && (f.unit.index == Unit::kAll || f.unit.index == index);
}

bool FaultInjector::dropped(UnitKind kind, std::size_t index, double t_s) const {
  for (const Fault& f : timeline_.faults) {
    if (f.kind == FaultKind::kDropout && matches(f, kind, index) && f.active_at(t_s)) {
      return true;
    }
  }
  return false;
}

std::uint8_t FaultInjector::gnss_method(std::size_t index, double t_s, std::uint8_t normal) const {
  for (const Fault& f : timeline_.faults) {
    if (f.kind == FaultKind::kFixDegraded && matches(f, UnitKind::kGnss, index) &&
        f.active_at(t_s) && f.fix_method != Fault::kNoFixMethod) {
      return f.fix_method;
    }
  }
  return normal;
}

double FaultInjector::gnss_hdop(std::size_t index, double t_s, double normal) const {
  for (const Fault& f : timeline_.faults) {
    if (f.kind == FaultKind::kFixDegraded && matches(f, UnitKind::kGnss, index) &&
        f.active_at(t_s) && !std::isnan(f.fix_hdop)) {
      return f.fix_hdop;
    }
  }
  return normal;
}

double FaultInjector::gnss_latency_s(std::size_t index, double t_s) const {
  for (const Fault& f : timeline_.faults) {
    if (f.kind == FaultKind::kLatency && matches(f, UnitKind::kGnss, index) && f.active_at(t_s)) {
      return f.delay_s;
    }
  }
  return 0.0;
}

const Fault* FaultInjector::address_fault(UnitKind kind, std::size_t index, double t_s) const {
  for (const Fault& f : timeline_.faults) {
    if ((f.kind == FaultKind::kAddressChange || f.kind == FaultKind::kAddressTaken) &&
        matches(f, kind, index) && f.active_at(t_s)) {
      return &f;
    }
  }
  return nullptr;
}

void FaultInjector::alter(UnitKind kind, std::size_t index, double t_s, double& a, double& b) {
  std::array<double, 2> delta{};  // in the file's units (m, deg, m/s)
  bool changed = false;
  for (std::size_t i = 0; i < timeline_.faults.size(); ++i) {
    const Fault& f = timeline_.faults[i];
    State& st = state_[i];
    if (!matches(f, kind, index)) {
      continue;
    }
    const std::size_t slot = index < st.held.size() ? index : 0U;
    const bool active =
        f.kind == FaultKind::kSpike ? (!st.spike_done && t_s >= f.start_s) : f.active_at(t_s);
    if (!active) {
      if (t_s < f.start_s && f.kind == FaultKind::kFreeze) {
        st.held[slot] = std::array{a, b};
      }
      if (st.started && !st.cleared && t_s >= f.end_s()) {
        st.cleared = true;
        note(t_s, i, false);
      }
      continue;
    }
    if (!st.started) {
      st.started = true;
      note(t_s, i, true);
    }
    switch (f.kind) {
      case FaultKind::kFreeze:
        if (!st.held[slot]) {
          st.held[slot] = std::array{a, b};  // no sample before: hold this
        }
        a = (*st.held[slot])[0];
        b = (*st.held[slot])[1];
        changed = true;
        break;
      case FaultKind::kOffset:
        delta[0] += f.value[0];
        delta[1] += f.value[1];
        changed = true;
        break;
      case FaultKind::kSpike:
        delta[0] += f.value[0];
        delta[1] += f.value[1];
        st.spike_done = true;
        st.cleared = true;
        note(t_s, i, false);
        changed = true;
        break;
      case FaultKind::kDrift:
        delta[0] += f.value[0] * (t_s - f.start_s);
        delta[1] += f.value[1] * (t_s - f.start_s);
        changed = true;
        break;
      case FaultKind::kNoise: {
        std::normal_distribution<double> n01(0.0, 1.0);
        delta[0] += st.extra_std[0] * n01(rng_);
        delta[1] += st.extra_std[1] * n01(rng_);
        changed = true;
        break;
      }
      case FaultKind::kDropout:  // the node sends "not available" (dropped())
      default:                   // thruster kinds: apply_thrusters()
        break;
    }
  }
  if (!changed) {
    return;
  }
  ++counters_.samples_altered;
  switch (kind) {
    case UnitKind::kGnss: {
      // a, b are latitude and longitude: the offset in metres about the sample's own position.
      const plant::LatLon p = plant::flat_earth_to_geodetic({a, b}, delta[0], delta[1]);
      a = p.latitude_deg;
      b = p.longitude_deg;
      break;
    }
    case UnitKind::kGyro:
      a = dp::wrap_to_two_pi(a + delta[0] * kDegToRad);
      break;
    case UnitKind::kRateOfTurn:
      a += delta[0] * kDegToRad;
      break;
    case UnitKind::kMru:
      a += delta[0] * kDegToRad;
      b += delta[1] * kDegToRad;
      break;
    case UnitKind::kWind:
      a = std::max(0.0, a + delta[0]);
      b = dp::wrap_to_two_pi(b + delta[1] * kDegToRad);
      break;
    case UnitKind::kThruster:
    case UnitKind::kSensorBus:
    case UnitKind::kControlBus:
      break;
  }
}

void FaultInjector::apply_sensors(plant::SensorSamples& s) {
  if (timeline_.faults.empty()) {
    return;
  }
  for (plant::GnssSample& g : s.gnss) {
    const auto i = static_cast<std::size_t>(g.receiver);
    alter(UnitKind::kGnss, i, g.time_s, g.latitude_deg, g.longitude_deg);
    if (dropped(UnitKind::kGnss, i, g.time_s)) {
      ++counters_.samples_dropped;
    }
  }
  for (plant::GyroSample& g : s.gyro) {
    double unused = 0.0;
    const auto i = static_cast<std::size_t>(g.gyro);
    alter(UnitKind::kGyro, i, g.time_s, g.heading_rad, unused);
    if (dropped(UnitKind::kGyro, i, g.time_s)) {
      ++counters_.samples_dropped;
    }
  }
  for (plant::RateOfTurnSample& r : s.rate_of_turn) {
    double unused = 0.0;
    alter(UnitKind::kRateOfTurn, 0U, r.time_s, r.rate_rad_s, unused);
    if (dropped(UnitKind::kRateOfTurn, 0U, r.time_s)) {
      ++counters_.samples_dropped;
    }
  }
  for (plant::MruSample& m : s.mru) {
    const auto i = static_cast<std::size_t>(m.mru);
    alter(UnitKind::kMru, i, m.time_s, m.roll_rad, m.pitch_rad);
    if (dropped(UnitKind::kMru, i, m.time_s)) {
      ++counters_.samples_dropped;
    }
  }
  for (plant::AnemometerSample& w : s.anemometer) {
    alter(UnitKind::kWind, 0U, w.time_s, w.apparent_speed_m_s, w.apparent_angle_rad);
    if (dropped(UnitKind::kWind, 0U, w.time_s)) {
      ++counters_.samples_dropped;
    }
  }
}

}  // namespace dp::faults
