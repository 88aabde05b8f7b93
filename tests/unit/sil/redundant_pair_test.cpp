// A redundant pair of controllers in the closed loop, SIL (issue 13): two DpNodes, A and B, on
// the same memory buses against the plant node, the firmware defaults, holding 10 min in
// condition 2 (sim_host/scenarios/redundancy/pair_base.toml); each case adds what happens to the
// controllers. Asserted from the plant's truth and the nodes' records:
// - never both command in one step, and after the first command there is always one that does
//   except across a takeover (at most the peer timeout plus a period);
// - the takeover comes within 1 s of the active one falling silent (killed, hung) or reporting
//   itself less healthy than the standby (its own sensor bus interface down), and is
//   bumpless: no drive's command changes by more than 2 % of its rating between the last
//   command of one and the first of the other, and the setpoint is the same (0.06 m, 0.01 deg);
// - the ship holds: within 5 m and 3 deg of the setpoint from 60 s to the end;
// - one fault, one alert: from the first event on, the expected alerts in both instances' logs,
//   and on the operator panel one per fault (controller_takeover naming the failed instance,
//   standby_controller_lost/degraded naming the standby; a sensor bus fault of the active one
//   adds its own diagnosis, sent before it yielded), nothing else;
// - a hung or restarted instance comes back as the standby and does not take the drives back;
// - a partition of the pair's own frames (a deaf control bus receive path, a peer state that
//   does not arrive while its commands do) never makes both command;
// - the control bus cut into two segments (a broken cable) never makes both command: the
//   standby still hears the peer on the sensor bus (the pair's second path) or, with the
//   control bus alone, lost it together with drives, and claims nothing; an active one left
//   with no drive yields; one alert, control_bus_split, where the drives are split; a standby
//   restarted during the cut follows the active one; an active one that dies with drives'
//   nodes is taken over from (silent on both buses);
// - an instance's own CAN controller going bus-off (the fault timeline's bus_off) is that bus
//   down to it: the active one yields, the standby is reported lost.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/app/alarms.hpp"
#include "firmware/math/angles.hpp"
#include "firmware/programs/alert_unit_text.hpp"
#include "sim_host/sil/dpnode_loop.hpp"
#include "sim_host/sil/firmware_default.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::sil {
namespace {

using Event = SilScenario::ControllerEvent;

struct Case {
  std::string name;
  std::vector<Event> events;
  int switches{0};          ///< expected changes of the commanding instance
  int final_commanding{0};  ///< who commands at the end
  /// The alerts expected from the first event on, in time order, in both instances' logs
  /// ("A name": raised by A, sent or, as standby, logged only).
  std::vector<std::string> alerts;
  /// What the operator panel saw rise from the first event on (DpAlertEvent frames, in order,
  /// "name (unit)"): one per fault.
  std::vector<std::string> panel;
  /// The heading held (start and setpoint, rad); 0: the scenario's (north).
  double heading_rad{0.0};
  /// The standby never resynchronises to the active one (its setpoint, datum and mode agree).
  bool no_resync{false};
  /// Bus faults of a timeline (a controller's own CAN controller: bus_off).
  std::vector<faults::Fault> faults{};
  /// The panel is cut off from the one that commands for this long (s; 0: never without a
  /// DpStatus, takeovers included): a split that puts them on two sides.
  double panel_cut_s{0.0};
  /// The pair's states on the sensor bus too (the second path, the firmware default).
  bool second_path{true};
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

Event kill(std::uint8_t i, double start, double duration = -1.0) {
  return Event{i, Event::Kind::kKill, start, duration};
}
Event hang(std::uint8_t i, double start, double duration) {
  return Event{i, Event::Kind::kHang, start, duration};
}
Event sensor_bus_down(std::uint8_t i, double start, double duration) {
  return Event{i, Event::Kind::kSensorBusDown, start, duration};
}

Event deaf(std::uint8_t i, double start, double duration) {
  return Event{i, Event::Kind::kControlBusDeaf, start, duration};
}
Event unheard(std::uint8_t i, double start, double duration = -1.0) {
  return Event{i, Event::Kind::kPeerUnheard, start, duration};
}
// The control bus cut in two: instance i and the drives of `far_mask` (thruster indices) on
// one side, the other instance, the panel and the other drives on the other.
Event split(std::uint8_t i, double start, double duration, std::uint32_t far_mask) {
  Event e{i, Event::Kind::kControlBusSplit, start, duration};
  e.far_thruster_mask = far_mask;
  return e;
}
// Instance i's CAN controller on `bus`: error passive for 0.2 s, then bus-off until the
// driver's restart at start + duration (the fault timeline's bus_off).
faults::Fault bus_off(std::uint8_t i, faults::UnitKind bus, double start, double duration) {
  faults::Fault f;
  f.unit.kind = bus;
  f.kind = faults::FaultKind::kBusOff;
  f.start_s = start;
  f.duration_s = duration;
  f.bus.passive_s = 0.2;
  f.bus.instance = i;
  f.label = "bus_off";
  return f;
}

// A drive's feedback stops (its CAN node died; the unit still follows the commands it gets).
faults::Fault feedback_lost(const std::string& thruster_id, double start) {
  faults::Fault f;
  f.unit.kind = faults::UnitKind::kThruster;
  f.unit.thruster_id = thruster_id;
  f.kind = faults::FaultKind::kFeedbackLost;
  f.start_s = start;
  f.label = "feedback_lost " + thruster_id;
  return f;
}

struct Outcome {
  RunRecord rec;
  RunInfo info;
};

Outcome run_case(const Case& c) {
  auto loaded = load_sil_scenario(std::string(DP_SIL_SCENARIO_DIR) + "/redundancy/pair_base.toml");
  EXPECT_TRUE(loaded.ok()) << loaded.error().message();
  SilScenario sc = std::move(loaded).value();
  EXPECT_TRUE(sc.redundant_pair);
  sc.controller_events = c.events;
  sc.pair_state_on_sensor_bus = c.second_path;
  sc.faults.faults.insert(sc.faults.faults.end(), c.faults.begin(), c.faults.end());
  if (c.heading_rad != 0.0) {
    sc.start[2] = c.heading_rad;
    sc.target[2] = c.heading_rad;
    sc.plant.plant.initial.eta[5] = c.heading_rad;
  }
  resolve_firmware_default(sc);
  Outcome o;
  o.rec = run_dpnode(sc, sc.controller, nullptr, o.info, {});
  return o;
}

class RedundantPair : public ::testing::TestWithParam<Case> {};

TEST_P(RedundantPair, OneCommandsTakeoverIsBumplessAndTheShipHolds) {
  const Case& c = GetParam();
  const Outcome o = run_case(c);
  const RunRecord& rec = o.rec;
  const RunInfo& info = o.info;
  ASSERT_GE(info.engaged_at_s, 0.0);
  std::vector<double> starts;  // of the events and the bus faults
  for (const Event& e : c.events) starts.push_back(e.start_s);
  for (const faults::Fault& f : c.faults) starts.push_back(f.start_s);
  const double t_event = starts.empty() ? 1e9 : *std::min_element(starts.begin(), starts.end());

  EXPECT_EQ(info.both_active_steps, 0) << c.name << ": both commanded";
  // The panel sees a DpStatus throughout (a takeover's 0.5 s is inside its 1 s timeout), or,
  // cut off from the one that commands, finds it missing within its timeout, for the cut.
  std::printf("%-22s panel without DpStatus %.1f s (from %.1f s)\n", c.name.c_str(),
              0.1 * static_cast<double>(info.panel_status_lost_steps), info.panel_status_lost_at_s);
  if (c.panel_cut_s == 0.0) {
    EXPECT_EQ(info.panel_status_lost_steps, 0) << c.name;
  } else {
    EXPECT_NEAR(0.1 * static_cast<double>(info.panel_status_lost_steps), c.panel_cut_s, 1.2)
        << c.name;
    // Its 1 s timeout after the last DpStatus, which may come up to 2 periods after the cut.
    EXPECT_LE(info.panel_status_lost_at_s, t_event + 1.5) << c.name;
  }
  // Without a command only across a takeover: the peer timeout (0.4 s) plus a period, per switch.
  EXPECT_LE(info.no_active_steps, 5L * std::max(1, c.switches)) << c.name;
  ASSERT_EQ(static_cast<int>(info.pair_switches.size()), c.switches) << c.name;
  for (const RunInfo::PairSwitch& s : info.pair_switches) {
    std::printf(
        "%-22s switch %s -> %s at %.1f s after %.1f s without: drive step %.2f %%, "
        "setpoint step %.3f m / %.4f deg\n",
        c.name.c_str(), s.from == 0 ? "A" : "B", s.to == 0 ? "A" : "B", s.time_s, s.gap_s,
        100.0 * s.max_command_step_ratio, s.setpoint_step_m, s.setpoint_step_rad * kDegPerRad);
    EXPECT_LE(s.gap_s, 1.0) << c.name << ": takeover later than 1 s";
    // ... and within 1 s of the fault that caused it (silence, or a health report).
    const bool after_a_fault = std::any_of(starts.begin(), starts.end(), [&](double start_s) {
      return s.time_s >= start_s && s.time_s - start_s <= 1.0;
    });
    EXPECT_TRUE(after_a_fault) << c.name << ": a switch at " << s.time_s << " s";
    EXPECT_LE(s.max_command_step_ratio, 0.02) << c.name << ": thrust step";
    EXPECT_LE(s.setpoint_step_m, 0.06) << c.name;
    EXPECT_LE(s.setpoint_step_rad * kDegPerRad, 0.01) << c.name;
  }
  ASSERT_FALSE(rec.commanding.empty());
  EXPECT_EQ(rec.commanding.back(), c.final_commanding) << c.name;

  double excursion_m = 0.0, heading_deg = 0.0;
  for (std::size_t k = 0; k < rec.time_s.size(); ++k) {
    if (rec.time_s[k] < 60.0) continue;
    const Eigen::Vector3d e = rec.eta_true[k] - rec.setpoint[k];
    excursion_m = std::max(excursion_m, std::hypot(e[0], e[1]));
    heading_deg = std::max(heading_deg, std::abs(wrap_to_pi(e[2])) * kDegPerRad);
  }
  // One fault, one alert, over both instances' alert streams.
  std::vector<std::pair<TimeNs, std::string>> rises;
  for (const auto* changes : {&rec.alert_changes, &rec.alert_changes_b}) {
    for (const app::AlertChange& a : *changes) {
      const double t = static_cast<double>(a.time_ns) * 1e-9;
      if (t >= t_event && a.state == app::AlertState::kActiveUnacknowledged &&
          a.previous == app::AlertState::kNormal) {
        rises.emplace_back(a.time_ns, std::string(changes == &rec.alert_changes ? "A " : "B ") +
                                          app::alarm_name(a.alarm));
      }
    }
  }
  std::sort(rises.begin(), rises.end());
  std::vector<std::string> raised;
  std::string list;  // with the times, for the log
  for (const auto& r : rises) {
    raised.push_back(r.second);
    char at[32];
    std::snprintf(at, sizeof at, " %.1f s", static_cast<double>(r.first) * 1e-9);
    list += (list.empty() ? "" : ", ") + r.second + at;
  }
  std::printf(
      "%-22s excursion %.2f m, heading %.2f deg, takeovers A %llu B %llu, stalls A %llu, "
      "resyncs B %llu, alerts: %s\n",
      c.name.c_str(), excursion_m, heading_deg, static_cast<unsigned long long>(info.takeovers[0]),
      static_cast<unsigned long long>(info.takeovers[1]),
      static_cast<unsigned long long>(info.stalls[0]),
      static_cast<unsigned long long>(info.peer_resyncs[1]), list.empty() ? "none" : list.c_str());
  EXPECT_LE(excursion_m, 5.0) << c.name;
  EXPECT_LE(heading_deg, 3.0) << c.name;
  if (c.no_resync) {
    EXPECT_EQ(info.peer_resyncs[1], 0U) << c.name << ": B resynchronised to A";
  }
  EXPECT_EQ(raised, c.alerts) << c.name << ": " << list;
  // What the bridge was told: the panel's alert rises from the first event on.
  std::vector<std::string> panel;
  for (const app::AlertChange& a : rec.panel_alert_rises) {
    if (static_cast<double>(a.time_ns) * 1e-9 < t_event) continue;
    std::string n = app::alarm_name(a.alarm);
    if (a.unit != app::kNoAlertUnit) {
      char u[48];
      (void)programs::format_alert_unit(a.alarm, a.unit, u, sizeof u);
      n += std::string(" (") + u + ")";
    }
    panel.push_back(n);
  }
  std::string panel_list;
  for (const std::string& n : panel) panel_list += (panel_list.empty() ? "" : ", ") + n;
  std::printf("%-22s panel: %s\n", c.name.c_str(), panel.empty() ? "none" : panel_list.c_str());
  EXPECT_EQ(panel, c.panel) << c.name << ": " << panel_list;
}

std::vector<Case> all_cases() {
  std::vector<Case> cases{
      Case{"fault_free", {}, 0, 0, {}, {}},
      // SIGKILL of the active one; restarted a minute later as a fresh process: it listens,
      // finds B active and stays the standby.
      Case{"kill_active",
           {kill(0U, 300.0, 60.0)},
           1,
           1,
           {"B controller_takeover"},
           {"controller_takeover (controller A)"}},
      Case{"kill_active_for_good",
           {kill(0U, 300.0)},
           1,
           1,
           {"B controller_takeover"},
           {"controller_takeover (controller A)"}},
      // SIGSTOP of the active one for 3 s and 60 s: B takes over; A's first cycle after it
      // sees its own gap, listens, and follows B (the both-active attempt).
      Case{"hang_active_3s",
           {hang(0U, 300.0, 3.0)},
           1,
           1,
           {"B controller_takeover"},
           {"controller_takeover (controller A)"}},
      Case{"hang_active_60s",
           {hang(0U, 300.0, 60.0)},
           1,
           1,
           {"B controller_takeover"},
           {"controller_takeover (controller A)"}},
      // Shorter than the peer timeout: no takeover, no alert.
      Case{"hang_active_0.3s", {hang(0U, 300.0, 0.3)}, 0, 0, {}, {}},
      // The standby dies: the active one says so, once, and goes on.
      Case{"kill_standby",
           {kill(1U, 300.0)},
           0,
           0,
           {"A standby_controller_lost"},
           {"standby_controller_lost (controller B)"}},
      Case{"hang_standby_3s",
           {hang(1U, 300.0, 3.0)},
           0,
           0,
           {"A standby_controller_lost"},
           {"standby_controller_lost (controller B)"}},
      // B starts two minutes late (A engaged meanwhile): it takes A's datum and setpoint and
      // engages from A's state; then A dies and B holds the same setpoint.
      Case{"late_standby_then_kill_active",
           {kill(1U, 0.0, 120.0), kill(0U, 300.0)},
           1,
           1,
           {"A standby_controller_lost", "B controller_takeover"},
           {"standby_controller_lost (controller B)", "controller_takeover (controller A)"}},
      // Back and forth: A hangs (B takes over), later B hangs (A, now standby, takes back).
      Case{"hang_a_then_hang_b",
           {hang(0U, 300.0, 3.0), hang(1U, 450.0, 3.0)},
           2,
           0,
           {"B controller_takeover", "A controller_takeover"},
           {"controller_takeover (controller A)", "controller_takeover (controller B)"}},
      // A heading off the DpRedundancy frame's 2e-4 rad grid (0.45 of a step: 0.9e-4 rad off
      // the value B decodes): B follows A without resynchronising (the tolerance is 0.6 of a
      // step, c7cf8d9; at 6e-5 rad B took the rounded value), and after A's kill holds A's
      // setpoint (the step assertions above).
      Case{"off_grid_heading_kill_active",
           {kill(0U, 300.0)},
           1,
           1,
           {"B controller_takeover"},
           {"controller_takeover (controller A)"},
           2618.45 * 2e-4,
           true},
      // The active one faulty while it still talks: its own sensor bus interface fails for a
      // minute (dead reckoning in A, every reference in B). B, healthier, takes over within
      // 0.4 s; A comes back as a full standby and B keeps the drives. The panel hears A's
      // diagnosis (sent in the cycles before it yielded) and B's takeover naming A.
      Case{"sensor_bus_down_active",
           {sensor_bus_down(0U, 300.0, 60.0)},
           1,
           1,
           {"A sensor_bus_down", "B controller_takeover"},
           {"sensor_bus_down", "controller_takeover (controller A)"}},
      // The standby's own sensor bus fails: a hidden failure, which the active one reports
      // (the standby's own alert stays in its log).
      Case{"sensor_bus_down_standby",
           {sensor_bus_down(1U, 300.0, 60.0)},
           0,
           0,
           {"B sensor_bus_down", "A standby_controller_degraded"},
           {"standby_controller_degraded (controller B)"}},
      // The partitions that made both command before 2026-12-24 (each instance heard the
      // other silent; without the fix the first four below commanded both for 598 steps,
      // the last for 996). The standby's control bus receive path fails for a minute: it
      // hears nothing, its control bus is down to it, and it claims nothing.
      Case{"control_bus_deaf_standby",
           {deaf(1U, 300.0, 60.0)},
           0,
           0,
           {"B control_bus_down", "A standby_controller_lost"},
           {"standby_controller_lost (controller B)"}},
      // The active one's: its control bus is down to it (0.3 s silent), so it is unable, and
      // deaf: it yields in that cycle (its diagnosis stays in its log) and B takes over.
      Case{"control_bus_deaf_active",
           {deaf(0U, 300.0, 60.0)},
           1,
           1,
           {"A control_bus_down", "B controller_takeover"},
           {"controller_takeover (controller A)"}},
      // The standby does not receive the active one's state (a filter or key fault) but
      // hears its verified commands: someone commands, so it waits, and reports itself
      // degraded (it could not follow the setpoint).
      Case{"peer_unheard_standby",
           {unheard(1U, 300.0, 60.0)},
           0,
           0,
           {"A standby_controller_degraded"},
           {"standby_controller_degraded (controller B)"}},
      // The active one does not hear the standby's state: the standby is lost to it.
      Case{"peer_unheard_active",
           {unheard(0U, 300.0, 60.0)},
           0,
           0,
           {"A standby_controller_lost"},
           {"standby_controller_lost (controller B)"}},
      Case{"peer_unheard_both",
           {unheard(0U, 300.0, 60.0), unheard(1U, 300.0, 60.0)},
           0,
           0,
           {"A standby_controller_lost"},
           {"standby_controller_lost (controller B)"}},
      // Deaf to the active one's state, the standby still takes over when its commands stop.
      Case{"peer_unheard_standby_then_kill_active",
           {unheard(1U, 300.0), kill(0U, 400.0)},
           1,
           1,
           {"A standby_controller_degraded", "B controller_takeover"},
           {"standby_controller_degraded (controller B)", "controller_takeover (controller A)"}},
      // A controller's own CAN controller fails (a transceiver): error passive for 0.2 s,
      // then bus-off for a minute until its driver restarts it. Bus-off takes no part in the
      // bus: the active one hears and sends nothing on its control bus and yields at once;
      // its diagnosis stays in its log. On the sensor bus it is that bus down to it.
      Case{"control_bus_off_active",
           {},
           1,
           1,
           {"A control_bus_down", "B controller_takeover"},
           {"controller_takeover (controller A)"},
           0.0,
           false,
           {bus_off(0U, faults::UnitKind::kControlBus, 300.0, 60.0)}},
      Case{"control_bus_off_standby",
           {},
           0,
           0,
           {"B control_bus_down", "A standby_controller_lost"},
           {"standby_controller_lost (controller B)"},
           0.0,
           false,
           {bus_off(1U, faults::UnitKind::kControlBus, 300.0, 60.0)}},
      Case{"sensor_bus_off_active",
           {},
           1,
           1,
           {"A sensor_bus_down", "B controller_takeover"},
           {"sensor_bus_down", "controller_takeover (controller A)"},
           0.0,
           false,
           {bus_off(0U, faults::UnitKind::kSensorBus, 300.0, 60.0)}},
      // The control bus cut in two for a minute, B with the stern tunnels and the starboard
      // main (2, 3, 6) on the far side: B hears its drives but not A, nor A's drives.
      Case{"control_bus_split_standby",
           {split(1U, 300.0, 60.0, 0b1001100U)},
           0,
           0,
           {"A control_bus_split", "B control_bus_split"},
           {"control_bus_split"}},
      // A and the same drives on the far side, B with the panel: B claims nothing, A keeps
      // its drives; the panel, cut from A, sees no alert, and its DpStatus missing (1 s).
      Case{"control_bus_split_active",
           {split(0U, 300.0, 60.0, 0b1001100U)},
           0,
           0,
           {"A control_bus_split", "B control_bus_split"},
           {},
           0.0,
           false,
           {},
           60.0},
      // B alone on the far side: it hears no drive, so it is deaf (its control bus down to
      // it) and claims nothing; to A its standby is lost.
      Case{"control_bus_split_standby_alone",
           {split(1U, 300.0, 60.0, 0U)},
           0,
           0,
           {"B control_bus_down", "A standby_controller_lost"},
           {"standby_controller_lost (controller B)"}},
      // B and every drive on the far side: A hears the panel alone. It yields after 2
      // periods without a drive or the peer, B takes over (break before make): it hears A's
      // state on the sensor bus alone, so A, though it would lead, commands no drive of B's. The
      // panel is cut from the one that commands: no alert, its DpStatus missing (noted on issue
      // 13).
      Case{"control_bus_split_drives_with_standby",
           {split(1U, 300.0, 60.0, 0b1111111U)},
           1,
           1,
           {"B controller_takeover", "A no_thruster_available", "A thruster_feedback_lost",
            "A thruster_feedback_lost", "A thruster_feedback_lost", "A thruster_feedback_lost",
            "A thruster_feedback_lost", "A thruster_feedback_lost", "A thruster_feedback_lost",
            "B operator_heartbeat_lost"},
           {},
           0.0,
           false,
           {},
           60.0},
      // The standby restarted during the cut (killed 10 s into it, back 5 s later): a fresh
      // process that never heard the peer on the control bus hears it on the sensor bus,
      // active, and follows it. With the control bus alone it claimed when its listen window
      // ended: 437 steps of both commanding, each its own side (dp-sim,
      // redundancy/pair_control_bus_split_standby_restarted.toml, state_on_sensor_bus false).
      Case{"control_bus_split_standby_restarted",
           {split(1U, 300.0, 60.0, 0b1001100U), kill(1U, 310.0, 5.0)},
           0,
           0,
           {"A control_bus_split", "B control_bus_split", "B control_bus_split"},
           {"control_bus_split"}},
      // The active one dies in the same cycle as three drives' CAN nodes (one supply): with
      // the control bus alone that is the pattern of a cut, and nothing took over. Silent on
      // the sensor bus too, it is gone: B takes over and commands all seven.
      Case{"active_dies_with_drives_nodes",
           {kill(0U, 300.0)},
           1,
           1,
           {"B controller_takeover", "B thruster_feedback_lost", "B thruster_feedback_lost",
            "B thruster_feedback_lost", "B consequence"},
           {"controller_takeover (controller A)", "thruster_feedback_lost (thruster 3)",
            "thruster_feedback_lost (thruster 4)", "thruster_feedback_lost (thruster 7)",
            "consequence"},
           0.0,
           false,
           {feedback_lost("stern_tunnel_1", 300.0), feedback_lost("stern_tunnel_2", 300.0),
            feedback_lost("main_starboard", 300.0)}}};
  // The control bus alone (state_on_sensor_bus false, a pair whose sensor buses are not one):
  // the drives' pattern tells the cut, as before the second path, with the same outcomes.
  for (const char* name : {"control_bus_split_standby", "control_bus_split_active",
                           "control_bus_split_drives_with_standby"}) {
    const auto it =
        std::find_if(cases.begin(), cases.end(), [&](const Case& c) { return c.name == name; });
    EXPECT_NE(it, cases.end()) << name;
    if (it != cases.end()) {
      Case c = *it;
      c.name = std::string("single_path_") + name;
      c.second_path = false;
      cases.push_back(c);
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Sil, RedundantPair, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = i.param.name;
                           std::replace(n.begin(), n.end(), '.', '_');
                           return n;
                         });

}  // namespace
}  // namespace dp::sil
