// Single failures in the closed loop, SIL (issue 13): each fault timeline of
// sim_host/scenarios/faults/timelines/ against hold_c2_fault.toml (20 min in condition 2, fault
// at 300 s) with the firmware default on the dpnode backend (the DpNode cycle dpfw runs; the
// faults act in the plant node, as dp-plant-node applies them in HIL).
//
// Asserted for every fault: the ship holds, i.e. the true position stays within 5 m of the
// setpoint and the heading within 3 deg from the fault's start to the end (issue 13's
// criteria, wave motion included). Asserted where the firmware detects the fault today: the
// alarm that says so rises within the stated detection time (measured 2026-12-17, bound about
// 1.3x). Where it does not (its row in faults/detections.toml has no alarm), the test prints
// DETECTION MISSING: those detections are issue 13's open work, not passed by this test. For a
// thruster fault, also: no uncommanded thrust, i.e. from the detection on the firmware commands the
// unit to zero (Enable 0, the stop request) and the unit's real thrust is below 2 % of its rating
// from 20 s after the detection to the end. And one fault, one alert: exactly one alert is raised
// from the fault's start on (firmware/app/alert_manager.hpp: the detecting alarm, naming the failed
// unit where its alarm has units), and it is still latched at the end (nobody acknowledges in
// this run); a sensor fault that ends is rectified by then (re-accepted, with the event).
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "firmware/app/alarms.hpp"
#include "firmware/math/angles.hpp"
#include "sim_host/sil/dpnode_loop.hpp"
#include "sim_host/sil/firmware_default.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::sil {
namespace {

namespace fs = std::filesystem;

// A row of sim_host/scenarios/faults/detections.toml, the one table of expected detections that
// the HIL failure run (tests/hil/closed_loop/check_faults.py) reads too.
struct Detection {
  std::string timeline;
  std::string alarm;        ///< empty: not detected today (issue 13)
  double max_delay_s{0.0};  ///< from the fault's start to the alarm's rise
  double measured_s{0.0};
  std::string thruster;  ///< the failed unit (thruster faults): must be stopped
  int unit{-1};          ///< the alert's unit where the row gives it (a bus: 0 sensor, 1 control)
  /// Without the failed unit the layout no longer survives its worst-case failure (a
  /// switchboard of the package's failure groups): the consequence analysis' alert follows the
  /// fault's, once. It names no unit: it says the ship has lost its redundancy.
  bool consequence{false};
};

// Refused (test failure naming the row and key) when a row has an unknown or a missing key.
std::vector<Detection> load_detections() {
  const std::string path = std::string(DP_SIL_SCENARIO_DIR) + "/faults/detections.toml";
  std::vector<Detection> out;
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    ADD_FAILURE() << path << ": " << e.description();
    return out;
  }
  EXPECT_EQ(root["format"].value_or(std::string{}), "dp-fault-detections-1") << path;
  const toml::array* rows = root["detection"].as_array();
  if (rows == nullptr) {
    ADD_FAILURE() << path << ": no [[detection]] rows";
    return out;
  }
  for (std::size_t i = 0; i < rows->size(); ++i) {
    const toml::table* t = rows->get(i)->as_table();
    const std::string row = path + ": detection[" + std::to_string(i) + "]";
    if (t == nullptr) {
      ADD_FAILURE() << row << ": expected a table";
      continue;
    }
    for (const auto& [k, v] : *t) {
      const std::string key(k.str());
      EXPECT_TRUE(key == "timeline" || key == "alarm" || key == "max_delay_s" ||
                  key == "measured_s" || key == "thruster" || key == "consequence" || key == "unit")
          << row << "." << key << ": unknown field";
    }
    Detection d;
    d.timeline = (*t)["timeline"].value_or(std::string{});
    d.alarm = (*t)["alarm"].value_or(std::string{});
    d.max_delay_s = (*t)["max_delay_s"].value_or(-1.0);
    d.measured_s = (*t)["measured_s"].value_or(-1.0);
    d.thruster = (*t)["thruster"].value_or(std::string{});
    d.consequence = (*t)["consequence"].value_or(false);
    d.unit = (*t)["unit"].value_or(-1);
    EXPECT_FALSE(d.timeline.empty()) << row << ".timeline: missing";
    if (!d.alarm.empty()) {
      EXPECT_GE(d.max_delay_s, 0.0) << row << ".max_delay_s: missing or negative";
      EXPECT_GE(d.measured_s, 0.0) << row << ".measured_s: missing or negative";
      EXPECT_LE(d.measured_s, d.max_delay_s) << row << ": measured above the bound";
    }
    out.push_back(d);
  }
  return out;
}

const std::vector<Detection>& detections() {
  static const std::vector<Detection> table = load_detections();
  return table;
}

const Detection* detection(const std::string& name) {
  for (const Detection& d : detections()) {
    if (name == d.timeline) return &d;
  }
  return nullptr;
}

// The stems of the .toml files of faults/<dir>/, sorted.
std::vector<std::string> toml_stems(const char* dir) {
  std::vector<std::string> out;
  for (const auto& e :
       fs::directory_iterator(std::string(DP_SIL_SCENARIO_DIR) + "/faults/" + dir)) {
    if (e.path().extension() == ".toml") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> timelines() {
  return toml_stems("timelines");
}

// The largest true position (m) and heading (deg) error from the setpoint from t0_s to the end.
std::pair<double, double> largest_error_from(const RunRecord& rec, double t0_s) {
  double excursion_m = 0.0, heading_deg = 0.0;
  for (std::size_t k = 0; k < rec.time_s.size(); ++k) {
    if (rec.time_s[k] < t0_s) continue;
    const Eigen::Vector3d e = rec.eta_true[k] - rec.setpoint[k];
    excursion_m = std::max(excursion_m, std::hypot(e[0], e[1]));
    heading_deg = std::max(heading_deg, std::abs(wrap_to_pi(e[2])) * dp::kDegPerRad);
  }
  return {excursion_m, heading_deg};
}

// faults/hold_c2_fault.toml with `overrides` (the fault timeline, a seed, a duration), the
// firmware's default controller, on the dpnode backend. nullopt, with a test failure, when the
// scenario does not load.
struct FaultRun {
  SilScenario sc;
  RunInfo info;
  RunRecord rec;
};
std::optional<FaultRun> run_hold_c2(const std::vector<FieldOverride>& overrides) {
  auto loaded =
      load_sil_scenario(std::string(DP_SIL_SCENARIO_DIR) + "/faults/hold_c2_fault.toml", overrides);
  if (!loaded.ok()) {
    ADD_FAILURE() << loaded.error().message();
    return std::nullopt;
  }
  FaultRun r{std::move(loaded).value(), {}, {}};
  resolve_firmware_default(r.sc);
  r.rec = run_dpnode(r.sc, r.sc.controller, nullptr, r.info, {});
  return r;
}

class FailureMode : public ::testing::TestWithParam<std::string> {};

TEST_P(FailureMode, HoldsPositionAndRaisesTheAlarm) {
  const std::string name = GetParam();
  const Detection* d = detection(name);
  ASSERT_NE(d, nullptr) << name << ": every timeline needs a row in faults/detections.toml";
  const std::optional<FaultRun> run =
      run_hold_c2({{"faults.file", "\"timelines/" + name + ".toml\""}});
  ASSERT_TRUE(run);
  const auto& [sc, info, rec] = *run;
  ASSERT_FALSE(sc.faults.empty());
  ASSERT_GE(info.engaged_at_s, 0.0);
  ASSERT_FALSE(info.fault_events.empty()) << "the fault was never injected";
  const double t0 = info.fault_events.front().time_s;
  EXPECT_EQ(t0, sc.faults.faults.front().start_s);

  app::AlarmMask pre = 0;
  double excursion_m = 0.0, heading_deg = 0.0, delay_s = -1.0;
  std::string risen;
  app::AlarmMask want = 0U;  // the expected alarm's bit
  for (std::size_t b = 0; !d->alarm.empty() && b < app::kAlarmCount; ++b) {
    if (std::string(app::alarm_bit_name(b)) == d->alarm) want = app::AlarmMask{1U} << b;
  }
  if (!d->alarm.empty()) {
    ASSERT_NE(want, 0U) << d->alarm << " is not an alarm name";
  }
  for (std::size_t k = 0; k < rec.time_s.size(); ++k) {
    const double t = rec.time_s[k];
    const app::AlarmMask bits = rec.alarms[k];
    if (t < t0) {
      pre = bits;
      continue;
    }
    const app::AlarmMask up = bits & ~pre;
    for (std::size_t b = 0; b < app::kAlarmCount; ++b) {
      if ((up & (app::AlarmMask{1U} << b)) != 0U &&
          risen.find(app::alarm_bit_name(b)) == std::string::npos) {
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
  if (d->alarm.empty()) {
    std::printf("DETECTION MISSING %s (issue 13)\n", name.c_str());
    return;
  }
  ASSERT_GE(delay_s, 0.0) << name << ": " << d->alarm << " never rose";
  std::printf("  detected by %s after %.1f s (bound %.1f s, measured %.1f s)\n", d->alarm.c_str(),
              delay_s, d->max_delay_s, d->measured_s);
  EXPECT_LE(delay_s, d->max_delay_s) << name;

  // One fault, one alert, latched.
  std::size_t expected_unit = app::kNoAlertUnit;
  if (!d->thruster.empty()) {
    const auto& ids = rec.thruster_names;
    expected_unit =
        static_cast<std::size_t>(std::find(ids.begin(), ids.end(), d->thruster) - ids.begin());
  } else if (name.starts_with("gnss1") || name.starts_with("gyro1")) {
    expected_unit = 0U;  // the first position reference / gyro of the vessel package
  } else if (d->unit >= 0) {
    expected_unit = static_cast<std::size_t>(d->unit);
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
  // The fault's alert, and the consequence analysis' when the row says the remaining layout no
  // longer survives a switchboard's loss (after the fault's alert).
  ASSERT_EQ(raised.size(), d->consequence ? 2U : 1U)
      << name << ": one fault, one alert" << (d->consequence ? " and the consequence" : "")
      << "; got " << alert_list;
  if (d->consequence) {
    EXPECT_EQ(raised[1].alarm, app::Alarm::kConsequence) << name;
    EXPECT_GE(raised[1].time_ns, raised[0].time_ns) << name;
  }
  EXPECT_EQ(app::alarm_name(raised.front().alarm), d->alarm) << name;
  EXPECT_EQ(raised.front().unit, expected_unit) << name;
  // Nor a flicker of it (the reference alarms' off-delay, alarm_hold_reference_rejected_s).
  EXPECT_EQ(reactivations, 0) << name << ": the alert went active again while unacknowledged";
  ASSERT_NE(last, nullptr);
  EXPECT_NE(last->state, app::AlertState::kNormal) << name << ": the alert is still latched";
  const double fault_end_s = t0 + sc.faults.faults.front().duration_s;
  if (d->thruster.empty() && sc.faults.faults.front().duration_s > 0.0 &&
      fault_end_s + 30.0 < rec.time_s.back()) {
    EXPECT_EQ(last->state, app::AlertState::kRectifiedUnacknowledged)
        << name << ": the sensor is re-accepted after its fault";
  }
  if (d->thruster.empty()) return;

  // No uncommanded thrust from the failed unit.
  const auto& names = rec.thruster_names;
  const auto it = std::find(names.begin(), names.end(), d->thruster);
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
              d->thruster.c_str(), max_cmd, max_actual);
  EXPECT_EQ(max_cmd, 0.0) << name << ": the failed unit is still commanded";
  EXPECT_LE(max_actual, 0.02 * rated) << name << ": the failed unit still pushes";
}

// Two references left (issue 13, two-reference disagreement): GNSS 3 lost from 100 s, then GNSS 1
// drifts 5 cm/s from 300 s for 60 s. The vote needs three, so neither GNSS 1 nor 2 is rejected:
// the ship follows their mean (half the drift) and position_refs_disagree must warn, not later
// than 60 s into the drift (the low-passed difference reaches the 1.5 m gate at about 2 m of
// drift, 40 s plus the noise; measured 47.3 s on 2026-12-23); never before the drift (two healthy
// references agree for 200 s); the position holds (1.5 m: half the 3 m drift).
TEST(FailureModePair, TwoReferencesThatDisagreeAreFlagged) {
  const std::optional<FaultRun> run =
      run_hold_c2({{"faults.file", "\"pairs/gnss1_drift_gnss3_lost.toml\""},
                   {"simulation.duration_s", "600.0"}});
  ASSERT_TRUE(run);
  const auto& [sc, info, rec] = *run;
  ASSERT_GE(info.engaged_at_s, 0.0);
  const app::AlarmMask bit = app::alarm_bit(app::Alarm::kPositionRefsDisagree);
  const double drift_start_s = 300.0;
  double raised_s = -1.0, excursion_m = 0.0;
  for (std::size_t k = 0; k < rec.time_s.size(); ++k) {
    const double t = rec.time_s[k];
    if ((rec.alarms[k] & bit) != 0U && raised_s < 0.0) {
      raised_s = t;
    }
    if (t >= info.engaged_at_s + 60.0) {
      const Eigen::Vector3d e = rec.eta_true[k] - rec.setpoint[k];
      excursion_m = std::max(excursion_m, std::hypot(e[0], e[1]));
    }
  }
  std::printf(
      "two references: position_refs_disagree at %.1f s (drift from %.0f s), "
      "excursion %.2f m\n",
      raised_s, drift_start_s, excursion_m);
  ASSERT_GE(raised_s, 0.0) << "position_refs_disagree never rose";
  EXPECT_GE(raised_s, drift_start_s) << "raised before the drift: noise alone";
  EXPECT_LE(raised_s - drift_start_s, 60.0);
  EXPECT_LE(excursion_m, 5.0);
}

// GNSS quality feeds the weighting (issue 14): GNSS 1 1.2 m off (under the vote gate, so it is
// fused), once at its nominal HDOP and once stating HDOP 4 (below fix_max_hdop 5; with
// fix_nominal_hdop 1 its sigma counts x 4: 1/16 of the weight and of the position gain). The bias's
// effect is the mean east offset of the true position from the setpoint (from 60 s after the
// fault to the end) against the same run without the bias: at the nominal HDOP against the
// fault-free run, at HDOP 4 against HDOP 4 alone (de-weighting GNSS 1 leaves the ship on GNSS 2
// and 3, with their own errors). Measured 2026-12-24: 0.463 m at nominal, 0.119 m at HDOP 4.
TEST(FailureModePair, AReceiverStatingALargerHdopWeighsLess) {
  auto mean_east_m = [](const char* file) {
    const std::optional<FaultRun> run =
        run_hold_c2({{"faults.file", std::string("\"pairs/") + file + "\""},
                     {"simulation.duration_s", "600.0"}});
    if (!run) return std::nan("");
    const auto& [sc, info, rec] = *run;
    EXPECT_GE(info.engaged_at_s, 0.0);
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < rec.time_s.size(); ++k) {
      if (rec.time_s[k] >= 360.0) {
        sum += rec.eta_true[k][1] - rec.setpoint[k][1];
        ++n;
      }
      const bool rejected =
          (rec.alarms[k] & app::alarm_bit(app::Alarm::kPositionRefRejected)) != 0U;
      EXPECT_FALSE(rejected) << file << ": GNSS 1 stays in the fusion (" << rec.time_s[k] << " s)";
      if (rejected) break;
    }
    return n > 0 ? sum / n : std::nan("");
  };
  const double at_nominal = mean_east_m("gnss1_bias1.toml") - mean_east_m("gnss1_hdop09.toml");
  const double at_hdop4 = mean_east_m("gnss1_bias1_hdop4.toml") - mean_east_m("gnss1_hdop4.toml");
  std::printf(
      "GNSS 1 1.2 m east: the ship follows it by %.3f m at its nominal HDOP, %.3f m "
      "stating HDOP 4\n",
      at_nominal, at_hdop4);
  // Three equal references: about a third of the bias (the ship moves west to put the fused fix
  // on the setpoint). Stating HDOP 4: well under half of that.
  EXPECT_LT(at_nominal, -0.3);
  EXPECT_GT(at_hdop4, 0.4 * at_nominal);
  EXPECT_LT(at_hdop4, 0.0) << "still fused, with its small say";
}

// 1 % of the sensor bus's frames with a bit flipped (faults/bus/sensor_bus_corrupt1.toml; no CRC,
// as on vcan): a flipped low bit changes a value by little, a high one makes a spike of its
// sensor, which the sensor's own check reports (HIL, 2026-12-24: an MRU frame raised
// attitude_sensor_fault). Over six seeds: the ship holds, and every alert raised is the
// bus's frame-loss alarm or a sensor check's, each at most once per unit. Measured 2026-12-24:
// seeds 66 and 67 raised attitude_sensor_fault, the other four nothing; 0.24-0.33 m, at most
// 0.39 deg.
TEST(FailureModeBus, SensorBusCorruptionIsAtMostTheSpikesItsSensorsReport) {
  const std::vector<std::string> allowed{"sensor_bus_frame_loss", "attitude_sensor_fault",
                                         "wind_sensor_fault", "heading_ref_rejected",
                                         "position_ref_rejected"};
  int alerts_seen = 0;
  for (int seed = 65; seed <= 70; ++seed) {
    const std::optional<FaultRun> run =
        run_hold_c2({{"faults.file", "\"bus/sensor_bus_corrupt1.toml\""},
                     {"plant.seed", std::to_string(seed)},
                     {"simulation.duration_s", "600.0"}});
    ASSERT_TRUE(run);
    const auto& [sc, info, rec] = *run;
    ASSERT_GE(info.engaged_at_s, 0.0);
    const auto [excursion_m, heading_deg] = largest_error_from(rec, 300.0);
    std::vector<std::pair<std::string, std::size_t>> raised;
    for (const app::AlertChange& c : rec.alert_changes) {
      if (static_cast<double>(c.time_ns) * 1e-9 >= 300.0 &&
          c.previous == app::AlertState::kNormal && c.state != app::AlertState::kNormal) {
        raised.emplace_back(app::alarm_name(c.alarm), c.unit);
      }
    }
    std::string list;
    for (const auto& [name, unit] : raised) {
      list += (list.empty() ? "" : ", ") + name + " unit " + std::to_string(unit);
      EXPECT_NE(std::find(allowed.begin(), allowed.end(), name), allowed.end())
          << "seed " << seed << ": " << name;
      EXPECT_EQ(std::count(raised.begin(), raised.end(), std::make_pair(name, unit)), 1)
          << "seed " << seed << ": " << name << " twice";
    }
    alerts_seen += static_cast<int>(raised.size());
    std::printf(
        "sensor bus 1 %% corrupt, seed %d: excursion %.2f m, heading %.2f deg, alerts: %s\n", seed,
        excursion_m, heading_deg, list.empty() ? "none" : list.c_str());
    EXPECT_LE(excursion_m, 5.0) << seed;
    EXPECT_LE(heading_deg, 3.0) << seed;
  }
  std::printf("alerts over the six seeds: %d\n", alerts_seen);
}

// The table has no row for a timeline that does not exist (a renamed file would leave it dead).
TEST(FailureModeTable, EveryRowNamesATimeline) {
  const std::vector<std::string> names = timelines();
  ASSERT_FALSE(detections().empty());
  for (const Detection& d : detections()) {
    EXPECT_NE(std::find(names.begin(), names.end(), d.timeline), names.end())
        << d.timeline << ": no timelines/" << d.timeline << ".toml";
  }
}

INSTANTIATE_TEST_SUITE_P(Timelines, FailureMode, ::testing::ValuesIn(timelines()),
                         [](const auto& p) { return p.param; });

// Events that are no failure (faults/benign/): a NAME-bound sensor whose device claims another
// address keeps its role (issue 14); a bus whose frames come late by its delay and jitter (the
// HIL's sensor bus 100 +- 50 ms, control bus 20 +- 10 ms: within every timeout, and a reorder
// inside the SID window is no loss). From the event on: no alert at all, the ship holds (the
// same 5 m / 3 deg), and the firmware's address book followed each move.
std::vector<std::string> benign_timelines() {
  return toml_stems("benign");
}

class BenignEvent : public ::testing::TestWithParam<std::string> {};

TEST_P(BenignEvent, RaisesNoAlertAndHolds) {
  const std::string name = GetParam();
  const std::optional<FaultRun> run =
      run_hold_c2({{"faults.file", "\"benign/" + name + ".toml\""}});
  ASSERT_TRUE(run);
  const auto& [sc, info, rec] = *run;
  ASSERT_GE(info.engaged_at_s, 0.0);
  ASSERT_FALSE(info.fault_events.empty()) << "the event was never injected";
  const double t0 = info.fault_events.front().time_s;
  const auto [excursion_m, heading_deg] = largest_error_from(rec, t0);
  std::string raised;
  for (const app::AlertChange& c : rec.alert_changes) {
    if (static_cast<double>(c.time_ns) * 1e-9 >= t0 && c.state != app::AlertState::kNormal &&
        c.previous == app::AlertState::kNormal) {
      raised += std::string(raised.empty() ? "" : ", ") + app::alarm_name(c.alarm);
    }
  }
  // Moves: one per claim of another address (address_change: there, and back if it clears).
  std::size_t want_moves = 0U;
  for (const faults::Fault& f : sc.faults.faults) {
    if (f.kind == faults::FaultKind::kAddressChange) {
      want_moves += std::isfinite(f.duration_s) && f.end_s() < rec.time_s.back() ? 2U : 1U;
    }
  }
  std::printf(
      "%-26s excursion %.2f m, heading %.2f deg, address claims %llu, moves %llu, "
      "alerts: %s\n",
      name.c_str(), excursion_m, heading_deg, static_cast<unsigned long long>(info.address_claims),
      static_cast<unsigned long long>(info.address_moves),
      raised.empty() ? "none" : raised.c_str());
  EXPECT_TRUE(raised.empty()) << name << ": " << raised;
  EXPECT_LE(excursion_m, 5.0) << name;
  EXPECT_LE(heading_deg, 3.0) << name;
  EXPECT_EQ(info.address_moves, want_moves) << name;
}

INSTANTIATE_TEST_SUITE_P(Benign, BenignEvent, ::testing::ValuesIn(benign_timelines()),
                         [](const auto& p) { return p.param; });

}  // namespace
}  // namespace dp::sil
