// Single failures in the closed loop, SIL (issue 13): each fault timeline of
// sim_host/scenarios/faults/timelines/ against hold_c2_fault.toml (20 min in condition 2, fault
// at 300 s) with the firmware default on the dpnode backend (the DpNode cycle dpfw runs; the
// faults act in the plant node, as dp-plant-node applies them in HIL).
//
// Asserted for every fault: the ship holds, i.e. the true position stays within 5 m of the
// setpoint and the heading within 3 deg from the fault's start to the end (issue 13's
// criteria, wave motion included). Asserted where the firmware detects the fault today: the
// alarm that says so rises within the stated detection time (measured 2026-12-17, bound about
// 1.3x). Where it does not (kDetection has no alarm), the test prints DETECTION MISSING: those
// detections are issue 13's open work, not passed by this test. For a thruster fault, also: no
// uncommanded thrust, i.e. from the detection on the firmware commands the unit to zero
// (Enable 0, the stop request) and the unit's real thrust is below 2 % of its rating from 20 s
// after the detection to the end. And one fault, one alert: exactly one alert is raised from
// the fault's start on (firmware/app/alert_manager.hpp: the detecting alarm, naming the failed
// unit where its alarm has units), and it is still latched at the end (nobody acknowledges in
// this run); a sensor fault that ends is rectified by then (re-accepted, with the event).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "firmware/app/alarms.hpp"
#include "firmware/math/angles.hpp"
#include "sim_host/sil/dpnode_loop.hpp"
#include "sim_host/sil/firmware_default.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::sil {
namespace {

namespace fs = std::filesystem;

struct Detection {
  const char* timeline;
  const char* alarm;              ///< nullptr: not detected today (issue 13)
  double max_delay_s;             ///< from the fault's start to the alarm's rise
  double measured_s;              ///< 2026-12-21 (two-time-scale plant)
  const char* thruster{nullptr};  ///< the failed unit (thruster faults): must be stopped
};

constexpr Detection kDetection[] = {
    {"bow_azimuth_feedback_lost", "thruster_feedback_lost", 1.0, 0.5, "bow_azimuth"},
    {"bow_tunnel_1_trip", "thruster_fault", 0.5, 0.0, "bow_tunnel_1"},
    // Silent drive failures (Ready, no Fault), found by firmware/app/thruster_monitor.hpp. A
    // unit stuck where it is (or a frozen feedback of a unit that still follows) is seen once
    // its command has moved away: 1 % of rating for 3 s (thrust), 0.35 rad for 2 s (azimuth).
    // How soon that happens depends on how much the demand moves: with the plant's
    // two-time-scale loads (default since 2026-12-21) the condition-2 demand is calmer and the
    // bow tunnel's command stays within 1 % of its frozen value for 77 s (3.2 s before), the
    // bow azimuth's within 0.35 rad for 11 s (3.6 s before). Until then the unit does what it
    // is told, so position is not at stake (the excursion bounds below hold).
    {"main_port_stuck", "thruster_mismatch", 25.0, 19.0, "main_port"},
    {"bow_tunnel_2_stuck_80", "thruster_mismatch", 3.5, 2.5, "bow_tunnel_2"},
    {"stern_tunnel_1_drive_off", "thruster_mismatch", 3.5, 2.4, "stern_tunnel_1"},
    {"main_starboard_drive_off", "thruster_mismatch", 3.5, 2.4, "main_starboard"},
    {"bow_azimuth_stuck", "thruster_mismatch", 15.0, 11.2, "bow_azimuth"},
    {"bow_tunnel_1_feedback_frozen", "thruster_mismatch", 100.0, 77.4, "bow_tunnel_1"},
    {"gnss1_bias", "position_ref_rejected", 150.0, 115.5},  // 3 m: slow, by the vote
    {"gnss1_drift", "position_ref_rejected", 95.0, 73.1},   // 5 cm/s: at about 3.7 m
    {"gnss1_dropout", "position_ref_lost", 3.0, 2.0},
    {"gnss1_freeze", "position_ref_rejected", 5.0, 3.8},
    {"gnss1_jump", "position_ref_rejected", 4.0, 3.0},
    {"gnss1_noise10", "position_ref_rejected", 4.0, 3.1},
    {"gnss_all_dropout", "dead_reckoning", 3.0, 2.0},
    {"gyro1_drift", "heading_ref_rejected", 75.0, 56.1},  // 0.02 deg/s: at about 1.1 deg
    {"gyro1_dropout", "heading_ref_rejected", 6.5, 5.0},
    {"gyro1_freeze", "heading_ref_rejected", 5.0, 3.8},
    {"gyro1_step", "heading_ref_rejected", 4.0, 3.0},
    {"mru1_dropout", "attitude_lost", 4.0, 3.0},
    {"wind_dropout", "wind_lost", 3.0, 2.1},
    // firmware/app/wind_check.hpp: a frozen reading after 10 identical 1 Hz samples, a spike at
    // once.
    {"wind_freeze", "wind_sensor_fault", 10.5, 8.0},
    {"wind_spike", "wind_sensor_fault", 0.5, 0.0},
    // The rate of turn's age (timeout_rate_of_turn_s), and the MRU step check
    // (firmware/app/attitude_check.hpp): before it, a roll spike moved every antenna through the
    // lever-arm correction and the position checks rejected them all (dead_reckoning).
    {"rot_dropout", "rate_of_turn_lost", 1.5, 1.0},
    {"mru1_spike", "attitude_sensor_fault", 0.5, 0.0},
};

const Detection* detection(const std::string& name) {
  for (const Detection& d : kDetection) {
    if (name == d.timeline) return &d;
  }
  return nullptr;
}

std::vector<std::string> timelines() {
  std::vector<std::string> out;
  for (const auto& e :
       fs::directory_iterator(std::string(DP_SIL_SCENARIO_DIR) + "/faults/timelines")) {
    if (e.path().extension() == ".toml") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class FailureMode : public ::testing::TestWithParam<std::string> {};

TEST_P(FailureMode, HoldsPositionAndRaisesTheAlarm) {
  const std::string name = GetParam();
  const Detection* d = detection(name);
  ASSERT_NE(d, nullptr) << name << ": every timeline needs a row in kDetection";
  auto loaded = load_sil_scenario(std::string(DP_SIL_SCENARIO_DIR) + "/faults/hold_c2_fault.toml",
                                  {{"faults.file", "\"timelines/" + name + ".toml\""}});
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  SilScenario sc = std::move(loaded).value();
  ASSERT_FALSE(sc.faults.empty());
  resolve_firmware_default(sc);
  RunInfo info;
  const RunRecord rec = run_dpnode(sc, sc.controller, nullptr, info, {});
  ASSERT_GE(info.engaged_at_s, 0.0);
  ASSERT_FALSE(info.fault_events.empty()) << "the fault was never injected";
  const double t0 = info.fault_events.front().time_s;
  EXPECT_EQ(t0, sc.faults.faults.front().start_s);

  std::uint32_t pre = 0;
  double excursion_m = 0.0, heading_deg = 0.0, delay_s = -1.0;
  std::string risen;
  std::uint32_t want = 0U;  // the expected alarm's bit
  for (std::size_t b = 0; d->alarm != nullptr && b < app::kAlarmCount; ++b) {
    if (std::string(app::alarm_bit_name(b)) == d->alarm) want = std::uint32_t{1U} << b;
  }
  if (d->alarm != nullptr) {
    ASSERT_NE(want, 0U) << d->alarm << " is not an alarm name";
  }
  for (std::size_t k = 0; k < rec.time_s.size(); ++k) {
    const double t = rec.time_s[k];
    const std::uint32_t bits = rec.alarms[k];
    if (t < t0) {
      pre = bits;
      continue;
    }
    const std::uint32_t up = bits & ~pre;
    for (std::size_t b = 0; b < app::kAlarmCount; ++b) {
      if ((up & (1U << b)) != 0U && risen.find(app::alarm_bit_name(b)) == std::string::npos) {
        risen += std::string(risen.empty() ? "" : ", ") + app::alarm_bit_name(b);
      }
    }
    if (delay_s < 0.0 && (up & want) != 0U) delay_s = t - t0;
    pre &= bits;
    const Eigen::Vector3d e = rec.eta_true[k] - rec.setpoint[k];
    excursion_m = std::max(excursion_m, std::hypot(e[0], e[1]));
    heading_deg = std::max(heading_deg, std::abs(wrap_to_pi(e[2])) * dp::kDegPerRad);
  }
  std::printf("%-26s excursion %.2f m, heading %.2f deg, alarms risen: %s\n", name.c_str(),
              excursion_m, heading_deg, risen.empty() ? "none" : risen.c_str());
  EXPECT_LE(excursion_m, 5.0) << name;
  EXPECT_LE(heading_deg, 3.0) << name;
  if (d->alarm == nullptr) {
    std::printf("DETECTION MISSING %s (issue 13)\n", name.c_str());
    return;
  }
  ASSERT_GE(delay_s, 0.0) << name << ": " << d->alarm << " never rose";
  std::printf("  detected by %s after %.1f s (bound %.1f s, measured %.1f s)\n", d->alarm, delay_s,
              d->max_delay_s, d->measured_s);
  EXPECT_LE(delay_s, d->max_delay_s) << name;

  // One fault, one alert, latched.
  std::size_t expected_unit = app::kNoAlertUnit;
  if (d->thruster != nullptr) {
    const auto& ids = rec.thruster_names;
    expected_unit = static_cast<std::size_t>(
        std::find(ids.begin(), ids.end(), std::string(d->thruster)) - ids.begin());
  } else if (name.starts_with("gnss1") || name.starts_with("gyro1")) {
    expected_unit = 0U;  // the first position reference / gyro of the vessel package
  }
  std::vector<app::AlertChange> raised;
  int reactivations = 0;
  const app::AlertChange* last = nullptr;  // the raised alert's latest change
  for (const app::AlertChange& c : rec.alert_changes) {
    const bool rise = c.state == app::AlertState::kActiveUnacknowledged ||
                      (c.state == app::AlertState::kActiveAcknowledged &&
                       c.priority == app::AlertPriority::kCaution);
    // A rise of an alert already on the list (rectified, not yet acknowledged, active again)
    // is the same alert: counted as a re-activation, not as another alert.
    const bool listed = std::any_of(raised.begin(), raised.end(), [&](const app::AlertChange& r) {
      return r.alarm == c.alarm && r.unit == c.unit;
    });
    if (static_cast<double>(c.time_ns) * 1e-9 >= t0 && rise) {
      if (listed) {
        ++reactivations;
      } else {
        raised.push_back(c);
      }
    }
    if (!raised.empty() && c.alarm == raised.front().alarm && c.unit == raised.front().unit) {
      last = &c;
    }
  }
  std::string alert_list;
  for (const app::AlertChange& c : raised) {
    alert_list += std::string(alert_list.empty() ? "" : ", ") + app::alarm_name(c.alarm) +
                  (c.unit == app::kNoAlertUnit ? "" : " unit " + std::to_string(c.unit));
  }
  std::printf("  alerts raised: %s (re-activated while unacknowledged: %d)\n",
              alert_list.empty() ? "none" : alert_list.c_str(), reactivations);
  ASSERT_EQ(raised.size(), 1U) << name << ": one fault, one alert; got " << alert_list;
  EXPECT_STREQ(app::alarm_name(raised.front().alarm), d->alarm) << name;
  EXPECT_EQ(raised.front().unit, expected_unit) << name;
  // Nor a flicker of it (the reference alarms' off-delay, alarm_hold_reference_rejected_s).
  EXPECT_EQ(reactivations, 0) << name << ": the alert went active again while unacknowledged";
  ASSERT_NE(last, nullptr);
  EXPECT_NE(last->state, app::AlertState::kNormal) << name << ": the alert is still latched";
  const double fault_end_s = t0 + sc.faults.faults.front().duration_s;
  if (d->thruster == nullptr && sc.faults.faults.front().duration_s > 0.0 &&
      fault_end_s + 30.0 < rec.time_s.back()) {
    EXPECT_EQ(last->state, app::AlertState::kRectifiedUnacknowledged)
        << name << ": the sensor is re-accepted after its fault";
  }
  if (d->thruster == nullptr) return;

  // No uncommanded thrust from the failed unit.
  const auto& names = rec.thruster_names;
  const auto it = std::find(names.begin(), names.end(), std::string(d->thruster));
  ASSERT_NE(it, names.end()) << d->thruster;
  const auto unit = static_cast<std::size_t>(it - names.begin());
  ASSERT_EQ(rec.thruster_actual_N.size(), rec.time_s.size());
  const double rated = sc.plant.plant.thrusters.at(unit).max_forward_thrust_N;
  double max_cmd = 0.0, max_actual = 0.0;
  for (std::size_t k = 0; k < rec.time_s.size(); ++k) {
    const double t = rec.time_s[k];
    if (t > t0 + delay_s + 0.15)
      max_cmd = std::max(max_cmd, std::abs(rec.thruster_thrust_N[k][unit]));
    if (t > t0 + delay_s + 20.0) {
      max_actual = std::max(max_actual, std::abs(rec.thruster_actual_N[k][unit]));
    }
  }
  std::printf("  %s after detection: command max %.0f N, thrust max %.0f N (20 s on)\n",
              d->thruster, max_cmd, max_actual);
  EXPECT_EQ(max_cmd, 0.0) << name << ": the failed unit is still commanded";
  EXPECT_LE(max_actual, 0.02 * rated) << name << ": the failed unit still pushes";
}

INSTANTIATE_TEST_SUITE_P(Timelines, FailureMode, ::testing::ValuesIn(timelines()),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace dp::sil
