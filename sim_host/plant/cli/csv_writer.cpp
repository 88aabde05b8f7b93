#include "sim_host/plant/cli/csv_writer.hpp"

#include <cmath>
#include <limits>

namespace dp::plant {

void write_csv_header(std::ostream& out, const Plant& plant) {
  out << "time_s,north_m,east_m,down_m,roll_deg,pitch_deg,heading_deg,"
         "surge_m_s,sway_m_s,heave_m_s,roll_rate_deg_s,pitch_rate_deg_s,yaw_rate_deg_s,"
         "surge_rel_m_s,sway_rel_m_s,"
         "thrust_X_N,thrust_Y_N,thrust_N_Nm,wind_X_N,wind_Y_N,wind_K_Nm,wind_N_Nm,"
         "wave1_X_N,wave1_Y_N,wave1_N_Nm,drift_X_N,drift_Y_N,drift_N_Nm,"
         "wave_elevation_m,current_north_m_s,current_east_m_s";
  for (std::size_t k = 0; k < plant.thruster_count(); ++k) {
    const auto& id = plant.thruster(k).spec().id;
    out << "," << id << "_thrust_N," << id << "_azimuth_deg";
  }
  for (const auto& g : plant.config().sensors.gnss) {
    out << "," << g.id << "_latitude_deg," << g.id << "_longitude_deg";
  }
  for (const auto& g : plant.config().sensors.gyro) {
    out << "," << g.id << "_heading_deg";
  }
  out << "\n";
}

void write_csv_row(std::ostream& out, const Plant& plant, const SensorSamples& latest) {
  const VesselTruth& t = plant.truth();
  const auto old_precision = out.precision(std::numeric_limits<double>::max_digits10 - 8);
  out << t.time_s << "," << t.eta[kSurge] << "," << t.eta[kSway] << "," << t.eta[kHeave] << ","
      << t.eta[kRoll] * kDegPerRad << "," << t.eta[kPitch] * kDegPerRad << ","
      << wrap_to_two_pi(t.eta[kYaw]) * kDegPerRad << "," << t.nu[kSurge] << "," << t.nu[kSway]
      << "," << t.nu[kHeave] << "," << t.nu[kRoll] * kDegPerRad << "," << t.nu[kPitch] * kDegPerRad
      << "," << t.nu[kYaw] * kDegPerRad << "," << t.nu_r[kSurge] << "," << t.nu_r[kSway] << ","
      << t.tau_thrusters_N[kSurge] + t.tau_external_N[kSurge] << ","
      << t.tau_thrusters_N[kSway] + t.tau_external_N[kSway] << ","
      << t.tau_thrusters_N[kYaw] + t.tau_external_N[kYaw] << "," << t.tau_wind_N[kSurge] << ","
      << t.tau_wind_N[kSway] << "," << t.tau_wind_N[kRoll] << "," << t.tau_wind_N[kYaw] << ","
      << t.tau_wave_first_order_N[kSurge] << "," << t.tau_wave_first_order_N[kSway] << ","
      << t.tau_wave_first_order_N[kYaw] << "," << t.tau_wave_drift_N[kSurge] << ","
      << t.tau_wave_drift_N[kSway] << "," << t.tau_wave_drift_N[kYaw] << "," << t.wave_elevation_m
      << "," << t.current_ned_m_s[0] << "," << t.current_ned_m_s[1];
  for (std::size_t k = 0; k < plant.thruster_count(); ++k) {
    const auto& th = plant.thruster(k);
    out << "," << th.thrust_N() << "," << th.azimuth_rad() * kDegPerRad;
  }
  out.precision(12);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < plant.config().sensors.gnss.size(); ++k) {
    double lat = nan, lon = nan;
    for (const auto& s : latest.gnss) {
      if (static_cast<std::size_t>(s.receiver) == k) {
        lat = s.latitude_deg;
        lon = s.longitude_deg;
      }
    }
    out << "," << lat << "," << lon;
  }
  out.precision(8);
  for (std::size_t k = 0; k < plant.config().sensors.gyro.size(); ++k) {
    double h = nan;
    for (const auto& s : latest.gyro) {
      if (static_cast<std::size_t>(s.gyro) == k) {
        h = s.heading_rad * kDegPerRad;
      }
    }
    out << "," << h;
  }
  out << "\n";
  out.precision(old_precision);
}

}  // namespace dp::plant
