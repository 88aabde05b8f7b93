#include "sim_host/sil/dpnode_loop.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "firmware/app/dp_node.hpp"
#include "firmware/math/angles.hpp"
#include "firmware/operator/operator_panel.hpp"
#include "firmware/protocol/message_spec.hpp"
#include "hal/can/memory_bus.hpp"
#include "hal/time/manual_clock.hpp"
#include "hal/time/monotonic_clock.hpp"
#include "sim_host/can_node/plant_node.hpp"
#include "sim_host/can_node/session_keys.hpp"
#include "sim_host/plant/plant.hpp"
#include "sim_host/sil/bus_fault_channel.hpp"
#include "sim_host/sil/controller_factory.hpp"

namespace dp::sil {
namespace {

using Segment = hal::MemoryBusSegment<5, 1024>;
using BusNode = Segment::Node;

Eigen::Vector3d horizontal(const plant::Vector6& v) {
  return {v[0], v[1], v[5]};
}

struct Rig {
  Segment sensor_seg;
  Segment control_seg;
  BusNode fw_sensor, fw_control, plant_sensor, plant_control, panel_control;
  BusNode fw_sensor_b, fw_control_b;  ///< instance B of a redundant pair
  /// dpfw's bus monitors (firmware/programs/bus_monitor.hpp): every frame of each bus, counted
  /// per identifier each second for the babbler check. Sensor, control.
  std::array<BusNode, 2> monitor;
  std::array<app::BusTalkerCount, 2> talkers;
  std::array<TimeNs, 2> window_start_ns{0, 0};
};

/// Whether event e holds at t.
bool event_on(const SilScenario::ControllerEvent& e, double t) {
  return t >= e.start_s - 1e-9 && (e.duration_s < 0.0 || t < e.start_s + e.duration_s - 1e-9);
}

/// What a scenario's [redundancy] events make of instance i at t: running, hung or dead.
enum class Life : std::uint8_t { kRunning, kHung, kDead };
Life life_at(const SilScenario& sc, std::size_t i, double t) {
  using Kind = SilScenario::ControllerEvent::Kind;
  Life l = Life::kRunning;
  for (const SilScenario::ControllerEvent& e : sc.controller_events) {
    if (e.instance == i && (e.kind == Kind::kKill || e.kind == Kind::kHang) && event_on(e, t)) {
      l = e.kind == Kind::kKill ? Life::kDead : Life::kHung;
    }
  }
  return l;
}

/// Instance i's own sensor bus interface is down at t (a sensor_bus_down event).
bool sensor_bus_down_at(const SilScenario& sc, std::size_t i, double t) {
  for (const SilScenario::ControllerEvent& e : sc.controller_events) {
    if (e.instance == i && e.kind == SilScenario::ControllerEvent::Kind::kSensorBusDown &&
        event_on(e, t)) {
      return true;
    }
  }
  return false;
}

/// A receive fault that drops instance `Peer`'s state: DpRedundancy and its authenticator.
template <std::uint32_t Peer>
bool drops_state_of(const hal::CanFrame& f) noexcept {
  return !f.extended && (f.id & ~protocol::kIdAuthOffset) == protocol::kIdDpRedundancyBase + Peer;
}

/// What instance i's node on either bus drops at t for peer_unheard (a key fault): its peer's
/// state frames (A does not hear B's state, B does not hear A's), or nothing (nullptr).
BusNode::ReceiveFault peer_state_fault_at(const SilScenario& sc, std::size_t i, double t) {
  const bool unheard =
      std::any_of(sc.controller_events.begin(), sc.controller_events.end(), [&](const auto& e) {
        return e.instance == i && event_on(e, t) &&
               e.kind == SilScenario::ControllerEvent::Kind::kPeerUnheard;
      });
  if (!unheard) {
    return nullptr;
  }
  return i == 0U ? drops_state_of<1U> : drops_state_of<0U>;
}

/// What instance i's control bus node does not receive at t: everything (control_bus_deaf), its
/// peer's state frames (peer_unheard: DpRedundancy of the other instance and its
/// authenticator), or nothing (nullptr).
BusNode::ReceiveFault control_receive_fault_at(const SilScenario& sc, std::size_t i, double t) {
  const bool deaf =
      std::any_of(sc.controller_events.begin(), sc.controller_events.end(), [&](const auto& e) {
        return e.instance == i && event_on(e, t) &&
               e.kind == SilScenario::ControllerEvent::Kind::kControlBusDeaf;
      });
  if (deaf) {
    return [](const hal::CanFrame&) noexcept { return true; };
  }
  return peer_state_fault_at(sc, i, t);
}

/// The control bus's segments at t (control_bus_split): the event's instance and its
/// far_thrusters on side 1; the other instance, the panel and the other drives on side 0; dpfw's
/// bus monitor taps both (it feeds the babbler check, which a split does not concern). The
/// control segment's attach order: A, plant (the drives), panel, monitor, B.
BusFaultChannel::Split control_split_at(const SilScenario& sc, double t) {
  BusFaultChannel::Split s;
  for (const SilScenario::ControllerEvent& e : sc.controller_events) {
    if (e.kind != SilScenario::ControllerEvent::Kind::kControlBusSplit || !event_on(e, t)) {
      continue;
    }
    s.on = true;
    s.node_side = {0U, 0U, 0U, BusFaultChannel::kTap, 0U};
    s.node_side[e.instance == 0U ? 0U : 4U] = 1U;
    s.drives_node = 1U;
    s.far_drives = e.far_thruster_mask;
  }
  return s;
}

/// Drive k's command as the drive takes it: a ratio of its rating, 0 when disabled.
double command_ratio(const app::DpNodeTelemetry& tm, std::size_t k) {
  return tm.thruster[k].enable ? tm.thruster[k].demand_ratio : 0.0;
}

void apply_estimator_overrides(const EstimatorOverrides& o, estimation::EstimatorConfig& e) {
  if (o.wind_feedforward_time_constant_s) {
    e.wind_feedforward_time_constant_s = *o.wind_feedforward_time_constant_s;
  }
  if (o.cutoff_rad_s) {
    e.observer.cutoff_rad_s = *o.cutoff_rad_s;
  }
  if (o.wave_frequency_rad_s) {
    e.observer.wave_frequency_rad_s = *o.wave_frequency_rad_s;
  }
  if (o.heading_kinematics_time_constant_s) {
    e.heading_kinematics_time_constant_s = *o.heading_kinematics_time_constant_s;
  }
  if (o.heading_kinematics_damping) {
    e.heading_kinematics_damping = *o.heading_kinematics_damping;
  }
  if (o.slow_fix_gain_exponent) {
    e.slow_fix_gain_exponent = *o.slow_fix_gain_exponent;
  }
  if (o.k4_mass_normalised) {
    e.observer.k4_mass_normalised = *o.k4_mass_normalised;
  }
  if (o.k3_over_k4) {
    e.observer.k3_over_k4 = *o.k3_over_k4;
  }
  if (o.bias_time_constant_s) {
    e.observer.bias_time_constant_s = *o.bias_time_constant_s;
  }
  for (std::size_t k = 0; k < estimation::kMaxReferences; ++k) {
    if (o.position_vote_gate_m) {
      e.position[k].vote_gate = (*o.position_vote_gate_m)[static_cast<Eigen::Index>(k)];
    }
    if (o.position_jump_gate_m) {
      e.position[k].jump_gate = *o.position_jump_gate_m;
    }
  }
}

}  // namespace

RunRecord run_dpnode(const SilScenario& sc, ControllerKind kind, control::Controller* external,
                     RunInfo& info, const Progress& progress) {
  info.backend = "dpnode";
  info.estimate = "firmware estimator (DpNode) from the plant's sensor PGNs on the sensor bus";
  info.controller = kind;

  app::DpNodeConfig cfg = vessel_node_config(sc);
  // The one period: DpNode::init pushes it into the estimator and the allocator.
  cfg.period_ns = static_cast<TimeNs>(std::llround(sc.control_period_s * 1e9));
  if (kind == ControllerKind::kFirmwareDefault) {
    throw std::runtime_error("controller kind \"default\" not resolved (resolve_firmware_default)");
  }
  // A host peer replaces the built-in controller, which is then the (configured, unused) paper law.
  cfg.controller_kind = kind.is_firmware() ? kind.firmware : app::builtin_controller("nmpc_paper");
  if (sc.taylor_order != 3 && external == nullptr && uses_taylor_order(kind)) {
    throw std::runtime_error(
        "controller.taylor_order: the firmware DpNode runs N = 3 only "
        "(use --backend core for N = 2 or 4)");
  }
  cfg.nmpc.horizon_s = sc.horizon_s;
  cfg.nmpc.axis_horizon_s = sc.axis_horizon_s;
  cfg.demand_filter_time_constant_s = sc.demand_filter_time_constant_s;
  cfg.nmpc.lambda1 = sc.lambda1;
  cfg.nmpc.lambda2 = sc.lambda2;
  cfg.nmpc.lambda3 = sc.lambda3;
  // nmpc_paper: W = scenario's (default I); nmpc_constrained: the firmware's default weight
  // (nmpc_constrained.json, in the node config) unless the scenario gives one.
  if (kind != builtin("nmpc_constrained") || sc.has_output_weight) {
    cfg.nmpc.output_weight = sc.output_weight;
  }
  cfg.limits.max_abs = sc.limits;
  apply_estimator_overrides(sc.estimator, cfg.estimator);
  // [model_error]: the firmware's control and observer models believe the scenario's model.
  if (sc.model_error.any()) {
    apply_model_error(sc, cfg.model_mass, cfg.model_damping);
    cfg.estimator.observer.mass = cfg.model_mass;
    cfg.estimator.observer.damping = cfg.model_damping;
  }
  cfg.setpoint.raw_step = sc.setpoint_mode == SetpointMode::kRawStep;
  const hal::MonotonicClock wall;
  cfg.compute_clock = &wall;
  // The simulated control bus is authenticated like the ship's (issue 16), on the lock-step
  // clock (freshness_clock nullptr: every node runs on it).
  const sim::BusKeys keys = sim::session_keys();
  cfg.security.operator_key = keys.operator_key;
  cfg.security.dpfw_key = keys.dpfw_key;
  const char* field = nullptr;
  if (app::validate_node_config(cfg, &field) != Status::kOk) {
    throw std::runtime_error(std::string("firmware refused the node config: field ") +
                             (field != nullptr ? field : "?"));
  }

  const bool pair = sc.redundant_pair;
  if (pair && external != nullptr) {
    throw std::runtime_error("redundancy.pair: a host peer controller runs in one node only");
  }
  const std::size_t instances = pair ? 2U : 1U;
  std::array<app::DpNodeConfig, 2> cfgs{cfg, cfg};
  for (std::size_t i = 0; i < instances && pair; ++i) {
    cfgs[i].redundancy.enabled = true;
    cfgs[i].redundancy.instance = static_cast<std::uint8_t>(i);
    cfgs[i].redundancy.state_on_sensor_bus = sc.pair_state_on_sensor_bus;
  }

  auto rig = std::make_unique<Rig>();
  if (rig->sensor_seg.attach(rig->fw_sensor) != Status::kOk ||
      rig->sensor_seg.attach(rig->plant_sensor) != Status::kOk ||
      rig->control_seg.attach(rig->fw_control) != Status::kOk ||
      rig->control_seg.attach(rig->plant_control) != Status::kOk ||
      rig->control_seg.attach(rig->panel_control) != Status::kOk ||
      rig->sensor_seg.attach(rig->monitor[0]) != Status::kOk ||
      rig->control_seg.attach(rig->monitor[1]) != Status::kOk ||
      (pair && (rig->sensor_seg.attach(rig->fw_sensor_b) != Status::kOk ||
                rig->control_seg.attach(rig->fw_control_b) != Status::kOk))) {
    throw std::runtime_error("memory bus: attach failed");
  }
  const std::array<BusNode*, 2> fw_sensor{&rig->fw_sensor, &rig->fw_sensor_b};
  const std::array<BusNode*, 2> fw_control{&rig->fw_control, &rig->fw_control_b};
  // The timeline's bus faults act on the medium (loss, delay, corruption, a babbler) and on
  // every node of the bus (interface_down), as in HIL. Seeded from the plant's seed.
  BusFaultChannel sensor_channel(sc.faults, faults::UnitKind::kSensorBus,
                                 sc.plant.plant.seed * 1000003U + 1U);
  BusFaultChannel control_channel(sc.faults, faults::UnitKind::kControlBus,
                                  sc.plant.plant.seed * 1000003U + 2U);
  if (!sensor_channel.empty()) {
    rig->sensor_seg.set_channel(&sensor_channel);
  }
  const bool splits = std::any_of(
      sc.controller_events.begin(), sc.controller_events.end(),
      [](const auto& e) { return e.kind == SilScenario::ControllerEvent::Kind::kControlBusSplit; });
  if (!control_channel.empty() || splits) {
    rig->control_seg.set_channel(&control_channel);
  }
  std::array<bool, 2> bus_was_down{false, false};  ///< sensor, control: an interface_down
  /// [sensor, control][instance]: the port as a bus_off left it
  std::array<std::array<hal::CanBusState, 2>, 2> port_was{};
  for (auto& bus : port_was) {
    bus.fill(hal::CanBusState::kActive);
  }

  plant::Plant pl(sc.plant.plant);
  sim::PlantNodeConfig plant_cfg = sim::plant_node_config_for(cfg.decoder);
  plant_cfg.dpfw_key = keys.dpfw_key;
  plant_cfg.verifier = cfg.security.verifier;
  sim::PlantNode plant_node(pl, plant_cfg, rig->plant_sensor, rig->plant_control);
  if (!sc.faults.empty()) {
    plant_node.set_faults(sc.faults);  // throws naming the fault and why
  }
  std::array<std::unique_ptr<app::DpNode>, 2> nodes{};
  auto start_node = [&](std::size_t i) {
    nodes[i] = std::make_unique<app::DpNode>();  // a fresh process: nothing kept
    if (nodes[i]->init(cfgs[i], *fw_sensor[i], *fw_control[i]) != Status::kOk) {
      throw std::runtime_error("firmware: DpNode::init refused the config");
    }
  };
  for (std::size_t i = 0; i < instances; ++i) {
    start_node(i);
  }
  if (external != nullptr) {
    nodes[0]->set_external_controller(external);
  }
  op::OperatorPanel panel;
  op::OperatorPanelConfig panel_cfg{};
  panel_cfg.operator_key = keys.operator_key;
  if (panel.init(rig->panel_control, panel_cfg) != Status::kOk) {
    throw std::runtime_error("operator panel: init failed");
  }

  const std::size_t n_thr = pl.thruster_count();
  RunRecord rec;
  std::vector<double> rated(n_thr);
  for (std::size_t k = 0; k < n_thr; ++k) {
    rec.thruster_names.push_back(pl.thruster(k).spec().id);
    rated[k] = pl.thruster(k).spec().max_forward_thrust_N;
  }

  hal::ManualClock clock(0);
  const auto steps = static_cast<long>(std::floor(sc.duration_s / sc.control_period_s + 1e-9));
  rec.time_s.reserve(static_cast<std::size_t>(steps + 1));
  const TimeNs engage_ns = static_cast<TimeNs>(std::llround(sc.engage_time_s * 1e9));
  bool requested = false;
  TimeNs last_request_ns = 0;
  std::array<std::uint32_t, 2> alert_cursor{};
  std::uint32_t alerts_lost = 0U;
  double engaged_at = -1.0;
  bool panel_had_status = false;  ///< the panel has had a DpStatus
  std::array<Life, 2> life{Life::kRunning, Life::kRunning};
  std::vector<TimeNs> panel_seen_ns(app::kAlertInstances, -1);
  std::vector<app::AlertState> panel_state(app::kAlertInstances, app::AlertState::kNormal);
  // The last instance that commanded, what it last sent and held, and when.
  int last_commanding = -1;
  double last_commanded_t = 0.0;
  std::vector<double> last_cmd(n_thr, 0.0);
  Eigen::Vector3d last_setpoint = Eigen::Vector3d::Zero();
  // The running instances whose role is active: how many, and the first (-1: none).
  auto active_instances = [&](int& first) {
    int n = 0;
    first = -1;
    for (std::size_t i = 0; i < instances; ++i) {
      if (life[i] == Life::kRunning && nodes[i]->telemetry().role == app::RedundancyRole::kActive) {
        ++n;
        first = first < 0 ? static_cast<int>(i) : first;
      }
    }
    return n;
  };
  const auto wall0 = std::chrono::steady_clock::now();
  for (long k = 0; k <= steps; ++k) {
    const TimeNs now = clock.now_ns();
    const double t = static_cast<double>(now) * 1e-9;
    plant_node.advance_to(now);
    if (!plant_node.plant_error().empty()) {
      throw std::runtime_error("plant: " + plant_node.plant_error());
    }
    for (std::size_t i = 0; i < instances && pair; ++i) {
      const Life l = life_at(sc, i, t);
      if (l == Life::kDead && life[i] != Life::kDead) {
        fw_sensor[i]->set_state(hal::CanBusState::kDown);  // its sockets are gone
        fw_control[i]->set_state(hal::CanBusState::kDown);
      } else if (l != Life::kDead && life[i] == Life::kDead) {
        for (BusNode* b : {fw_sensor[i], fw_control[i]}) {
          hal::CanRxFrame stale{};
          while (b->receive(stale) == Status::kOk) {
          }
          const bool bus_down = (b == fw_sensor[i] ? sensor_channel : control_channel).down_at(t);
          b->set_state(bus_down ? hal::CanBusState::kDown : hal::CanBusState::kActive);
        }
        start_node(i);  // restarted: a new process with new sockets
        alert_cursor[i] = 0U;
      }
      life[i] = l;
      // Its own sensor bus interface (a transceiver, a cable), or the whole bus: down, or back
      // and empty.
      const bool down = sensor_bus_down_at(sc, i, t) || sensor_channel.down_at(t);
      if (l != Life::kDead && down != (fw_sensor[i]->state() == hal::CanBusState::kDown)) {
        hal::CanRxFrame stale{};
        while (!down && fw_sensor[i]->receive(stale) == Status::kOk) {
        }
        fw_sensor[i]->set_state(down ? hal::CanBusState::kDown : hal::CanBusState::kActive);
      }
      // Its control bus receive path (control_bus_deaf, peer_unheard), and on the sensor bus
      // its peer's state (peer_unheard: the pair's second path).
      fw_control[i]->set_receive_fault(control_receive_fault_at(sc, i, t));
      fw_sensor[i]->set_receive_fault(peer_state_fault_at(sc, i, t));
    }
    if (splits) {
      control_channel.set_split(control_split_at(sc, t));
    }
    // A bus whose interface is down (the timeline's interface_down): every node on it, the
    // plant's, the panel's and each running instance's, until it comes back.
    for (std::size_t b = 0; b < 2U; ++b) {
      const bool down = (b == 0U ? sensor_channel : control_channel).down_at(t);
      if (down == bus_was_down[b]) {
        continue;
      }
      bus_was_down[b] = down;
      const hal::CanBusState st = down ? hal::CanBusState::kDown : hal::CanBusState::kActive;
      (b == 0U ? rig->plant_sensor : rig->plant_control).set_state(st);
      rig->monitor[b].set_state(st);
      if (b == 1U) {
        rig->panel_control.set_state(st);
      }
      for (std::size_t i = 0; i < instances; ++i) {
        const bool own_down = b == 0U && sensor_bus_down_at(sc, i, t);
        if (life[i] != Life::kDead && !own_down) {
          (b == 0U ? fw_sensor : fw_control)[i]->set_state(st);
        }
      }
    }
    // A controller's own CAN controller on a bus (the timeline's bus_off): error passive,
    // bus-off, restarted, as its SocketCanBus reads them from error frames. A port of a bus
    // that is down stays down.
    for (std::size_t b = 0; b < 2U; ++b) {
      for (std::size_t i = 0; i < instances; ++i) {
        const hal::CanBusState port = (b == 0U ? sensor_channel : control_channel)
                                          .port_state_at(t, static_cast<std::uint8_t>(i));
        if (port == port_was[b][i]) {
          continue;
        }
        port_was[b][i] = port;
        BusNode* n = (b == 0U ? fw_sensor : fw_control)[i];
        if (life[i] != Life::kDead && n->state() != hal::CanBusState::kDown) {
          n->set_state(port);
        }
      }
    }
    // The instance that commanded the drives in the previous step (A alone: always A).
    int commanding = -1;
    (void)active_instances(commanding);
    app::DpNode& lead = *nodes[static_cast<std::size_t>(commanding >= 0 ? commanding : 0)];
    // Operator: engage DP with the target at engage time; repeat once a second until engaged.
    if (now >= engage_ns && lead.mode() == app::DpMode::kStandby &&
        (!requested || now - last_request_ns >= kNsPerS)) {
      panel.request(app::ModeRequest::kDynamicPositioning, sc.target[0], sc.target[1],
                    sc.target[2]);
      requested = true;
      last_request_ns = now;
    }
    if (panel.run_cycle(now) != Status::kOk) {
      throw std::runtime_error("operator panel failed");
    }
    for (std::size_t a = 0; a < app::kAlertInstances; ++a) {
      const op::AlertView& v = panel.alerts()[a];
      if (v.known && v.received_ns > panel_seen_ns[a]) {
        // A rise: a change to active from normal (or the first frame of the alert).
        if (!v.repeated && v.last.state == app::AlertState::kActiveUnacknowledged &&
            (panel_seen_ns[a] < 0 || panel_state[a] == app::AlertState::kNormal)) {
          app::AlertChange c = v.last;
          c.time_ns = v.received_ns;
          rec.panel_alert_rises.push_back(c);
        }
        panel_seen_ns[a] = v.received_ns;
        panel_state[a] = v.last.state;
      }
    }
    rig->sensor_seg.deliver(now);
    rig->control_seg.deliver(now);
    for (std::size_t i = 0; i < instances; ++i) {
      if (life[i] == Life::kRunning && nodes[i]->run_cycle(now) != Status::kOk) {
        throw std::runtime_error("DpNode::run_cycle failed");
      }
    }
    rig->control_seg.deliver(now);
    rig->sensor_seg.deliver(now);
    // dpfw's bus monitors: a window each second, to every running instance (each has its own
    // monitor in a pair; they see the same bus).
    for (std::size_t b = 0; b < 2U; ++b) {
      hal::CanRxFrame rx{};
      while (rig->monitor[b].receive(rx) == Status::kOk) {
        rig->talkers[b].count(rx.frame.id, rx.frame.extended);
      }
      if (now - rig->window_start_ns[b] >= kNsPerS) {
        const app::BusLoadReport load = rig->talkers[b].take(now - rig->window_start_ns[b]);
        rig->window_start_ns[b] = now;
        for (std::size_t i = 0; i < instances; ++i) {
          if (life[i] == Life::kRunning) {
            nodes[i]->set_bus_load(b == 0U ? protocol::Bus::kSensor : protocol::Bus::kControl, load,
                                   now);
          }
        }
      }
    }

    // The operator panel without a DpStatus: cut off from the one that commands, or none does.
    panel_had_status = panel_had_status || panel.status().status_valid;
    if (pair && engaged_at >= 0.0 && panel_had_status && !panel.status().status_valid) {
      ++info.panel_status_lost_steps;
      if (info.panel_status_lost_at_s < 0.0) {
        info.panel_status_lost_at_s = t;
      }
    }
    // Who commanded this step: the running instances whose role is active.
    const int actives = active_instances(commanding);
    if (actives > 1) {
      ++info.both_active_steps;
    } else if (actives == 0 && last_commanding >= 0) {
      ++info.no_active_steps;
    }
    const app::DpNode& node = *nodes[static_cast<std::size_t>(commanding >= 0 ? commanding : 0)];
    const app::DpNodeTelemetry& tm = node.telemetry();
    if (commanding >= 0) {
      if (last_commanding >= 0 && commanding != last_commanding) {
        RunInfo::PairSwitch sw;
        sw.time_s = t;
        sw.from = last_commanding;
        sw.to = commanding;
        sw.gap_s = t - last_commanded_t;
        for (std::size_t i = 0; i < n_thr && i < tm.thruster_count; ++i) {
          sw.max_command_step_ratio =
              std::max(sw.max_command_step_ratio, std::abs(command_ratio(tm, i) - last_cmd[i]));
        }
        const Eigen::Vector3d d = tm.setpoint_raw - last_setpoint;
        sw.setpoint_step_m = std::hypot(d.x(), d.y());
        sw.setpoint_step_rad = std::abs(dp::wrap_to_pi(d.z()));
        info.pair_switches.push_back(sw);
      }
      last_commanding = commanding;
      last_commanded_t = t;
      for (std::size_t i = 0; i < n_thr && i < tm.thruster_count; ++i) {
        last_cmd[i] = command_ratio(tm, i);
      }
      last_setpoint = tm.setpoint_raw;
    }
    rec.commanding.push_back(commanding);
    const bool in_dp = tm.mode != app::DpMode::kStandby;
    if (in_dp && engaged_at < 0.0) {
      engaged_at = t;
    }
    const plant::VesselTruth& tr = pl.truth();
    rec.time_s.push_back(t);
    rec.eta_true.push_back(horizontal(tr.eta));
    rec.eta_est.push_back(tm.eta);
    rec.setpoint.push_back(in_dp ? tm.setpoint_ref : sc.start);
    rec.tau_cmd.push_back(tm.tau_cmd);
    rec.tau_alloc.push_back(tm.tau_allocated);
    rec.tau_plant.push_back(horizontal(tr.tau_thrusters_N));
    rec.tau_wind.push_back(horizontal(tr.tau_wind_N));
    rec.tau_wave1.push_back(horizontal(tr.tau_wave_first_order_N));
    rec.tau_drift.push_back(horizontal(tr.tau_wave_drift_N));
    std::vector<double> thrust(n_thr, 0.0), dir(n_thr, 0.0);
    for (std::size_t i = 0; i < n_thr && i < tm.thruster_count; ++i) {
      thrust[i] = tm.thruster[i].enable ? tm.thruster[i].demand_ratio * rated[i] : 0.0;
      dir[i] = tm.thruster[i].azimuth_rad;
    }
    rec.thruster_thrust_N.push_back(std::move(thrust));
    rec.thruster_direction_rad.push_back(std::move(dir));
    std::vector<double> actual(n_thr, 0.0);
    for (std::size_t i = 0; i < n_thr && i < pl.thruster_count(); ++i) {
      actual[i] = pl.thruster(i).thrust_N();
    }
    rec.thruster_actual_N.push_back(std::move(actual));
    rec.saturated.push_back(tm.saturated_surge || tm.saturated_sway || tm.saturated_yaw ? 1 : 0);
    rec.mode.push_back(static_cast<int>(tm.mode));
    rec.alarms.push_back(tm.active_alarms);
    for (std::size_t i = 0; i < instances; ++i) {
      std::vector<app::AlertChange>& out = i == 0 ? rec.alert_changes : rec.alert_changes_b;
      std::array<app::AlertChange, 16> changes{};
      const app::AlertManager& am = nodes[i]->alerts();
      for (std::size_t n = am.read_changes(alert_cursor[i], changes, alerts_lost); n > 0U;
           n = am.read_changes(alert_cursor[i], changes, alerts_lost)) {
        out.insert(out.end(), changes.begin(), changes.begin() + static_cast<std::ptrdiff_t>(n));
      }
    }
    rec.compute_ns.push_back(in_dp ? static_cast<double>(tm.controller_compute_ns) : 0.0);

    if (k == steps) {
      break;
    }
    if (clock.advance(cfg.period_ns) != Status::kOk) {
      throw std::runtime_error("clock");
    }
    if (progress && !progress(static_cast<double>(clock.now_ns()) * 1e-9)) {
      throw std::runtime_error("aborted");
    }
  }
  for (std::size_t i = 0; i < instances && pair; ++i) {
    const app::RedundancyCounters& rc = nodes[i]->redundancy().counters();
    info.takeovers[i] = rc.takeovers.value();
    info.stalls[i] = rc.stalls.value();
    info.peer_resyncs[i] = nodes[i]->counters().peer_resyncs.value();
  }
  const app::DpNode* node = nodes[0].get();
  info.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const auto& c = node->counters();
  info.failed_controller_steps = static_cast<long>(c.controller_failures.value());
  info.allocator_unattainable_steps =
      static_cast<long>(node->allocator().counters().unattainable_steps.value());
  info.engaged_at_s = engaged_at;
  const auto& book = node->decoder().address_book().counters();
  info.address_claims = book.claims.value();
  info.address_moves = book.moves.value();
  for (const faults::FaultEvent& e : plant_node.faults().events()) {
    info.fault_events.push_back(
        {plant_node.faults().timeline().faults[e.fault].label, e.time_s, e.started});
  }
  // The bus faults' events (the plant node's injector leaves them to the buses), from the
  // timeline: the lock-step loop applies them at their times exactly.
  for (const faults::Fault& f : sc.faults.faults) {
    if (faults::is_bus_fault(f.kind) && f.start_s <= rec.time_s.back()) {
      info.fault_events.push_back({f.label, f.start_s, true});
      if (f.end_s() <= rec.time_s.back()) {
        info.fault_events.push_back({f.label, f.end_s(), false});
      }
    }
  }
  std::sort(info.fault_events.begin(), info.fault_events.end(),
            [](const auto& a, const auto& b) { return a.time_s < b.time_s; });
  for (const auto* ch : {&sensor_channel, &control_channel}) {
    const BusFaultChannel::Counters& bc = ch->counters();
    if (!ch->empty()) {
      info.notes.push_back(std::string(ch == &sensor_channel ? "sensor" : "control") +
                           " bus faults: carried " + std::to_string(bc.carried) + ", lost " +
                           std::to_string(bc.lost) + ", corrupted " + std::to_string(bc.corrupted) +
                           ", delayed " + std::to_string(bc.delayed) + ", babbled " +
                           std::to_string(bc.babbled));
    }
  }
  if (engaged_at < 0.0) {
    info.notes.push_back("DP was never engaged (DpNode stayed in STANDBY)");
  }
  if (alerts_lost > 0U) {
    throw std::runtime_error("alert changes lost from the ring: " + std::to_string(alerts_lost));
  }
  info.notes.push_back("DpNode counters: estimator_failures " +
                       std::to_string(c.estimator_failures.value()) + ", setpoints_refused " +
                       std::to_string(c.setpoints_refused.value()) + ", alarm_raises " +
                       std::to_string(c.alarm_raises.value()) + ", tx_send_failures " +
                       std::to_string(c.tx_send_failures.value()));
  return rec;
}

}  // namespace dp::sil
