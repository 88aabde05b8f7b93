#include "sim_host/sil/sil_scenario.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <numbers>
#include <optional>

#include "firmware/vessel/default_vessel.hpp"
#include "sim_host/faults/fault_timeline.hpp"
#include "sim_host/plant/io/toml_fields.hpp"

namespace dp::sil {
namespace {

using plant::FieldError;

using plant::io::non_negative;
using plant::io::only_keys;
using plant::io::optional_table;
using plant::io::positive;
using plant::io::required_table;

using plant::io::join;
using plant::io::number;
using plant::io::text;

Eigen::Vector3d vector3(const toml::table& t, const std::string& tname, const std::string& key) {
  const std::string f = join(tname, key);
  const toml::node* node = t.get(key);
  const toml::array* a = node == nullptr ? nullptr : node->as_array();
  if (a == nullptr || a->size() != 3) {
    throw FieldError(f, "expected an array of 3 numbers");
  }
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node* n = a->get(i);
    if (n == nullptr) {
      throw FieldError(f, "expected an array of 3 numbers");
    }
    if (const auto* iv = n->as_integer()) {
      v[static_cast<Eigen::Index>(i)] = static_cast<double>(iv->get());
    } else if (const auto* fv = n->as_floating_point()) {
      v[static_cast<Eigen::Index>(i)] = fv->get();
    } else {
      throw FieldError(f, "expected an array of 3 numbers");
    }
    if (!std::isfinite(v[static_cast<Eigen::Index>(i)])) {
      throw FieldError(f, "must be finite");
    }
  }
  return v;
}

// The vessel package of the firmware side loads, and the plant has as many thrusters as it.
void check_vessel(const SilScenario& sc) {
  app::DpNodeConfig node;
  vessel::PackageError error{};
  if (vessel::node_config_from_package(sc.vessel_dir.c_str(), node, error) != Status::kOk) {
    throw FieldError("vessel", error.data());
  }
  if (node.allocator.thruster_count != sc.plant.plant.thrusters.size()) {
    throw FieldError("vessel",
                     "the package has " + std::to_string(node.allocator.thruster_count) +
                         " thrusters, the plant scenario " +
                         std::to_string(sc.plant.plant.thrusters.size()) +
                         " (plant.scenario's thrusters must be the package's thrusters.json)");
  }
}

SilScenario parse(const toml::table& root, const std::string& path) {
  only_keys(root, "",
            {"format", "name", "description", "vessel", "plant", "simulation", "initial",
             "setpoint", "controller", "limits", "estimator", "model_error", "metrics", "study",
             "faults", "redundancy"});
  SilScenario sc;
  sc.file = path;
  const std::string format = text(root, "", "format");
  if (format != "dp-sim scenario 1") {
    throw FieldError("format", "expected \"dp-sim scenario 1\", got \"" + format + "\"");
  }
  sc.name = text(root, "", "name");
  if (sc.name.empty()) {
    throw FieldError("name", "must not be empty");
  }
  sc.description = text(root, "", "description", "");

  // [plant]: a dp-plant scenario file, loaded by the plant's loader.
  const toml::table& pl = required_table(root, "plant");
  only_keys(pl, "plant",
            {"scenario", "gnss_rate_hz", "environment_rotation_deg", "seed", "datum_deg"});
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  sc.plant_file = (base / text(pl, "plant", "scenario")).lexically_normal().string();
  // [faults]: a fault timeline (sim_host/faults/README.md), path relative to this file.
  if (const toml::table* ft = optional_table(root, "faults"); ft != nullptr) {
    only_keys(*ft, "faults", {"file"});
    sc.faults_file = (base / text(*ft, "faults", "file")).lexically_normal().string();
    auto tl = faults::load_fault_timeline(sc.faults_file);
    if (!tl) {
      throw FieldError("faults.file", tl.error().message());
    }
    sc.faults = std::move(tl).value();  // bus faults act on the dpnode backend's memory buses
    if (const std::string clash = faults::bus_faults_clash(sc.faults, 0.0); !clash.empty()) {
      throw FieldError("faults.file", clash);
    }
  }
  // [redundancy]: a redundant pair of controllers and what happens to them (issue 13).
  if (const toml::table* rt = optional_table(root, "redundancy"); rt != nullptr) {
    only_keys(*rt, "redundancy", {"pair", "state_on_sensor_bus", "event"});
    const toml::node* pair = rt->get("pair");
    if (pair == nullptr || !pair->is_boolean()) {
      throw FieldError("redundancy.pair", "required, true or false");
    }
    sc.redundant_pair = pair->value_or(false);
    if (const toml::node* second = rt->get("state_on_sensor_bus"); second != nullptr) {
      if (!second->is_boolean()) {
        throw FieldError("redundancy.state_on_sensor_bus", "true or false");
      }
      sc.pair_state_on_sensor_bus = second->value_or(true);
    }
    if (const toml::node* ev = rt->get("event"); ev != nullptr) {
      const toml::array* rows = ev->as_array();
      if (rows == nullptr) {
        throw FieldError("redundancy.event", "expected an array of tables ([[redundancy.event]])");
      }
      if (!sc.redundant_pair) {
        throw FieldError("redundancy.event", "events need pair = true");
      }
      for (std::size_t i = 0; i < rows->size(); ++i) {
        const std::string at = "redundancy.event[" + std::to_string(i) + "]";
        const toml::node* row = rows->get(i);
        const toml::table* t = row != nullptr ? row->as_table() : nullptr;
        if (t == nullptr) {
          throw FieldError(at, "expected a table");
        }
        only_keys(*t, at, {"instance", "kind", "start_s", "duration_s", "far_thrusters"});
        SilScenario::ControllerEvent e;
        const std::string inst = text(*t, at, "instance");
        if (inst != "A" && inst != "B") {
          throw FieldError(join(at, "instance"), "\"A\" or \"B\", got \"" + inst + "\"");
        }
        e.instance = inst == "A" ? 0U : 1U;
        const std::string kind = text(*t, at, "kind");
        using Kind = SilScenario::ControllerEvent::Kind;
        if (kind == "kill") {
          e.kind = Kind::kKill;
        } else if (kind == "hang") {
          e.kind = Kind::kHang;
        } else if (kind == "sensor_bus_down") {
          e.kind = Kind::kSensorBusDown;
        } else if (kind == "control_bus_deaf") {
          e.kind = Kind::kControlBusDeaf;
        } else if (kind == "peer_unheard") {
          e.kind = Kind::kPeerUnheard;
        } else if (kind == "control_bus_split") {
          e.kind = Kind::kControlBusSplit;
        } else {
          throw FieldError(join(at, "kind"),
                           "\"kill\", \"hang\", \"sensor_bus_down\", \"control_bus_deaf\", "
                           "\"peer_unheard\" or \"control_bus_split\", got \"" +
                               kind + "\"");
        }
        if (const toml::node* far = t->get("far_thrusters"); far != nullptr) {
          const toml::array* ids = far->as_array();
          if (e.kind != Kind::kControlBusSplit) {
            throw FieldError(join(at, "far_thrusters"), "only for kind \"control_bus_split\"");
          }
          for (std::size_t k = 0; ids != nullptr && k < ids->size(); ++k) {
            const auto* id = ids->get(k)->as_string();
            if (id == nullptr) {
              throw FieldError(join(at, "far_thrusters"), "expected an array of thruster ids");
            }
            e.far_thrusters.push_back(id->get());
          }
          if (ids == nullptr) {
            throw FieldError(join(at, "far_thrusters"), "expected an array of thruster ids");
          }
        }
        e.start_s = number(*t, at, "start_s", -1.0);
        if (!(e.start_s >= 0.0)) {
          throw FieldError(join(at, "start_s"), "required, >= 0");
        }
        e.duration_s = number(*t, at, "duration_s", -1.0);
        if (t->get("duration_s") != nullptr && !(e.duration_s > 0.0)) {
          throw FieldError(join(at, "duration_s"), "must be > 0 (leave it out: to the end)");
        }
        if (e.kind == Kind::kHang && e.duration_s <= 0.0) {
          throw FieldError(join(at, "duration_s"), "a hang needs its duration");
        }
        sc.controller_events.push_back(e);
      }
    }
  }
  auto loaded = plant::load_scenario(sc.plant_file);
  if (!loaded.ok()) {
    throw FieldError("plant.scenario", loaded.error().message());
  }
  sc.plant = std::move(loaded).value();
  // A control bus split's drives, by the plant's thruster ids.
  for (std::size_t i = 0; i < sc.controller_events.size(); ++i) {
    SilScenario::ControllerEvent& e = sc.controller_events[i];
    for (const std::string& id : e.far_thrusters) {
      const auto& th = sc.plant.plant.thrusters;
      const auto it = std::find_if(th.begin(), th.end(), [&](const auto& x) { return x.id == id; });
      if (it == th.end()) {
        throw FieldError("redundancy.event[" + std::to_string(i) + "].far_thrusters",
                         "no thruster \"" + id + "\" in the plant scenario");
      }
      e.far_thruster_mask |= 1U << static_cast<unsigned>(it - th.begin());
    }
  }
  // The vessel package of the firmware side; the plant's thrusters must be its layout's.
  sc.vessel_dir = root.get("vessel") != nullptr
                      ? (base / text(root, "", "vessel")).lexically_normal().string()
                      : std::string(vessel::default_vessel_dir());
  check_vessel(sc);
  // Optional: every GNSS receiver of the plant's sensor file at this rate (what dp-plant-node
  // --gnss-rate-hz does in HIL), so a SIL run can mirror a HIL run without a copied sensor file.
  if (pl.get("gnss_rate_hz") != nullptr) {
    const double hz = positive(number(pl, "plant", "gnss_rate_hz"), "plant.gnss_rate_hz");
    if (hz > 100.0) {
      throw FieldError("plant.gnss_rate_hz", "must be at most 100 Hz");
    }
    for (auto& g : sc.plant.plant.sensors.gnss) {
      g.rate_hz = hz;
    }
  }
  // Optional: the site (issue 14): the plant's geodetic datum (where its NED origin is on Earth,
  // what its GNSS receivers report around) and the firmware's local origin, as an operator
  // gives it (dpfw --datum): the same point, so the two NED frames coincide.
  if (pl.get("datum_deg") != nullptr) {
    const toml::array* a = pl.get("datum_deg")->as_array();
    if (a == nullptr || a->size() != 2U || !(*a)[0].is_number() || !(*a)[1].is_number()) {
      throw FieldError("plant.datum_deg", "expected [latitude_deg, longitude_deg]");
    }
    const double lat = (*a)[0].value<double>().value_or(0.0);
    const double lon = (*a)[1].value<double>().value_or(0.0);
    if (!(std::abs(lat) <= 89.0)) {
      throw FieldError("plant.datum_deg", "latitude within +-89 deg");
    }
    if (!(lon >= -180.0 && lon <= 180.0)) {
      throw FieldError("plant.datum_deg", "longitude within -180..180 deg");
    }
    sc.plant.plant.sensors.datum = {lat, lon};
    sc.has_datum = true;
  }
  // Optional: wind, waves and current turned together by this angle (clockwise), so one
  // environment file serves every direction of a varied scenario set.
  if (pl.get("environment_rotation_deg") != nullptr) {
    const double r = number(pl, "plant", "environment_rotation_deg");
    if (std::abs(r) > 360.0) {
      throw FieldError("plant.environment_rotation_deg", "within +-360 deg");
    }
    auto& env = sc.plant.plant.environment;
    env.wind.from_direction_rad += r * kRadPerDeg;
    env.sea.from_direction_rad += r * kRadPerDeg;
    env.current.to_direction_rad += r * kRadPerDeg;
  }
  // Optional: the plant's random seed (waves, gusts, sensor noise) instead of the file's.
  if (pl.get("seed") != nullptr) {
    const double seed = number(pl, "plant", "seed");
    if (seed < 0.0 || seed > 4294967295.0 || seed != std::floor(seed)) {
      throw FieldError("plant.seed", "a whole number within 0..4294967295");
    }
    sc.plant.plant.seed = static_cast<std::uint64_t>(seed);
  }
  for (const auto& e : sc.plant.schedule) {
    bool any = !e.generalised_force_N.isZero();
    for (const auto& d : e.demands) {
      any = any || d.thrust_N != 0.0;
    }
    if (any || sc.plant.schedule.size() > 1) {
      throw FieldError("plant.scenario",
                       "the plant file has a [thrust] schedule; in SIL the controller drives the "
                       "thrusters (remove [thrust] from " +
                           sc.plant_file + ")");
    }
  }

  const toml::table& sim = required_table(root, "simulation");
  only_keys(sim, "simulation", {"duration_s", "control_period_s"});
  sc.duration_s = positive(number(sim, "simulation", "duration_s"), "simulation.duration_s");
  sc.control_period_s =
      positive(number(sim, "simulation", "control_period_s", 0.1), "simulation.control_period_s");
  if (sc.control_period_s > 1.0) {
    throw FieldError("simulation.control_period_s", "at most 1 s");
  }
  const double ratio = sc.control_period_s / sc.plant.plant.step_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0 - 1e-9) {
    throw FieldError("simulation.control_period_s", "must be a whole multiple of the plant step (" +
                                                        std::to_string(sc.plant.plant.step_s) +
                                                        " s)");
  }

  const toml::table& init = required_table(root, "initial");
  only_keys(init, "initial", {"north_m", "east_m", "heading_deg"});
  sc.start = {number(init, "initial", "north_m"), number(init, "initial", "east_m"),
              number(init, "initial", "heading_deg") * kRadPerDeg};
  sc.plant.plant.initial.eta.setZero();
  sc.plant.plant.initial.nu.setZero();
  sc.plant.plant.initial.eta[0] = sc.start[0];
  sc.plant.plant.initial.eta[1] = sc.start[1];
  sc.plant.plant.initial.eta[5] = sc.start[2];

  const toml::table& sp = required_table(root, "setpoint");
  only_keys(sp, "setpoint", {"mode", "time_s", "north_m", "east_m", "heading_deg"});
  const std::string mode = text(sp, "setpoint", "mode");
  if (mode == "raw_step") {
    sc.setpoint_mode = SetpointMode::kRawStep;
  } else if (mode == "reference_model") {
    sc.setpoint_mode = SetpointMode::kReferenceModel;
  } else {
    throw FieldError("setpoint.mode", "unknown mode \"" + mode + "\" (raw_step, reference_model)");
  }
  sc.engage_time_s = non_negative(number(sp, "setpoint", "time_s", 0.0), "setpoint.time_s");
  if (sc.engage_time_s >= sc.duration_s) {
    throw FieldError("setpoint.time_s", "must be before simulation.duration_s");
  }
  sc.target = {number(sp, "setpoint", "north_m"), number(sp, "setpoint", "east_m"),
               number(sp, "setpoint", "heading_deg") * kRadPerDeg};

  // [controller]: absent or kind = "default" -> the firmware's default controller and tuning
  // (what dpfw runs), filled in by resolve_firmware_default(); its parameters are not given here.
  static const toml::table kNoController{};
  const toml::table* ctl_table = optional_table(root, "controller");
  const toml::table& ctl = ctl_table != nullptr ? *ctl_table : kNoController;
  const std::string kind =
      ctl_table != nullptr ? text(ctl, "controller", "kind", "default") : "default";
  if (!parse_controller_kind(kind, sc.controller)) {
    throw FieldError("controller.kind",
                     "unknown controller \"" + kind + "\" (" + controller_kind_names() + ")");
  }
  if (sc.controller == ControllerKind::kFirmwareDefault) {
    // The default's law and tuning live in firmware/config; fields given here replace single
    // values of that tuning (dp-tune sweeps them this way). Its law and order are fixed.
    only_keys(ctl, "controller",
              {"kind", "horizon_s", "lambda1", "lambda2", "lambda3", "output_weight",
               "axis_horizon_s", "demand_filter_time_constant_s"});
  }
  only_keys(
      ctl, "controller",
      {"kind", "taylor_order", "horizon_s", "lambda1", "lambda2", "lambda3", "output_weight",
       "axis_horizon_s", "demand_filter_time_constant_s", "long_horizon_s", "shooting_intervals"});
  const double order = number(ctl, "controller", "taylor_order", 3.0);
  if (order != 2.0 && order != 3.0 && order != 4.0) {
    throw FieldError("controller.taylor_order", "must be 2, 3 or 4");
  }
  sc.taylor_order = static_cast<int>(order);
  // Other kinds need every parameter; the default takes those given as replacements.
  auto param = [&](const char* key, bool& given, auto check) {
    if (sc.controller == ControllerKind::kFirmwareDefault && ctl.get(key) == nullptr) {
      return std::optional<double>{};
    }
    given = true;
    return std::optional<double>{check(number(ctl, "controller", key), join("controller", key))};
  };
  const auto pos = [](double v, const std::string& f) { return positive(v, f); };
  const auto nonneg = [](double v, const std::string& f) { return non_negative(v, f); };
  if (auto v = param("horizon_s", sc.given.horizon_s, pos)) {
    sc.horizon_s = *v;
  }
  if (auto v = param("lambda1", sc.given.lambda1, nonneg)) {
    sc.lambda1 = *v;
  }
  if (auto v = param("lambda2", sc.given.lambda2, pos)) {
    sc.lambda2 = *v;
  }
  if (auto v = param("lambda3", sc.given.lambda3, nonneg)) {
    sc.lambda3 = *v;
  }
  if (ctl.get("demand_filter_time_constant_s") != nullptr) {
    sc.demand_filter_time_constant_s = vector3(ctl, "controller", "demand_filter_time_constant_s");
    sc.given.demand_filter = true;
    if ((sc.demand_filter_time_constant_s.array() < 0.0).any()) {
      throw FieldError("controller.demand_filter_time_constant_s", "must be >= 0 (0: none)");
    }
  }
  if (ctl.get("axis_horizon_s") != nullptr) {
    sc.axis_horizon_s = vector3(ctl, "controller", "axis_horizon_s");
    sc.given.axis_horizon = true;
    if ((sc.axis_horizon_s.array() < 0.0).any()) {
      throw FieldError("controller.axis_horizon_s", "every horizon must be >= 0 (0: horizon_s)");
    }
  }
  if (ctl.get("output_weight") != nullptr) {
    sc.has_output_weight = true;
    sc.output_weight = vector3(ctl, "controller", "output_weight");
    if ((sc.output_weight.array() <= 0.0).any()) {
      throw FieldError("controller.output_weight", "every weight must be positive");
    }
  }
  if (ctl.get("long_horizon_s") != nullptr) {
    sc.has_long_horizon = true;
    sc.long_horizon_s =
        positive(number(ctl, "controller", "long_horizon_s"), "controller.long_horizon_s");
  }
  if (ctl.get("shooting_intervals") != nullptr) {
    const double si = number(ctl, "controller", "shooting_intervals");
    if (si < 1.0 || si > 200.0 || si != std::floor(si)) {
      throw FieldError("controller.shooting_intervals", "must be a whole number within 1..200");
    }
    sc.has_shooting_intervals = true;
    sc.shooting_intervals = static_cast<int>(si);
  }

  // [limits]: absent -> the firmware default's generalised thrust limits.
  if (const toml::table* lim = optional_table(root, "limits")) {
    only_keys(*lim, "limits", {"surge_N", "sway_N", "yaw_Nm"});
    sc.has_limits = true;
    sc.limits = {positive(number(*lim, "limits", "surge_N"), "limits.surge_N"),
                 positive(number(*lim, "limits", "sway_N"), "limits.sway_N"),
                 positive(number(*lim, "limits", "yaw_Nm"), "limits.yaw_Nm")};
  } else if (sc.controller != ControllerKind::kFirmwareDefault) {
    throw FieldError("limits", "required with controller.kind \"" + kind +
                                   "\" (only the firmware default brings its own limits)");
  }

  if (const toml::table* e = optional_table(root, "estimator")) {
    only_keys(*e, "estimator",
              {"wind_feedforward_time_constant_s", "cutoff_rad_s", "wave_frequency_rad_s",
               "k4_mass_normalised", "k3_over_k4", "bias_time_constant_s", "position_vote_gate_m",
               "position_jump_gate_m", "slow_fix_gain_exponent",
               "heading_kinematics_time_constant_s", "heading_kinematics_damping"});
    EstimatorOverrides& o = sc.estimator;
    auto positive3 = [&](const char* key) {
      Eigen::Vector3d v = vector3(*e, "estimator", key);
      if ((v.array() <= 0.0).any()) {
        throw FieldError(join("estimator", key), "must be positive");
      }
      return v;
    };
    if (e->get("wind_feedforward_time_constant_s") != nullptr) {
      o.wind_feedforward_time_constant_s =
          non_negative(number(*e, "estimator", "wind_feedforward_time_constant_s"),
                       "estimator.wind_feedforward_time_constant_s");
    }
    if (e->get("cutoff_rad_s") != nullptr) {
      o.cutoff_rad_s = positive3("cutoff_rad_s");
    }
    if (e->get("heading_kinematics_time_constant_s") != nullptr) {
      o.heading_kinematics_time_constant_s =
          non_negative(number(*e, "estimator", "heading_kinematics_time_constant_s"),
                       "estimator.heading_kinematics_time_constant_s");
    }
    if (e->get("heading_kinematics_damping") != nullptr) {
      o.heading_kinematics_damping = positive(number(*e, "estimator", "heading_kinematics_damping"),
                                              "estimator.heading_kinematics_damping");
    }
    if (e->get("wave_frequency_rad_s") != nullptr) {
      o.wave_frequency_rad_s = positive3("wave_frequency_rad_s");
    }
    if (e->get("slow_fix_gain_exponent") != nullptr) {
      const double x = number(*e, "estimator", "slow_fix_gain_exponent");
      if (!(x >= 0.0 && x <= 1.0)) {
        throw FieldError("estimator.slow_fix_gain_exponent", "must be within [0, 1]");
      }
      o.slow_fix_gain_exponent = x;
    }
    if (e->get("k4_mass_normalised") != nullptr) {
      o.k4_mass_normalised = positive3("k4_mass_normalised");
    }
    if (e->get("k3_over_k4") != nullptr) {
      o.k3_over_k4 = positive(number(*e, "estimator", "k3_over_k4"), "estimator.k3_over_k4");
    }
    if (e->get("bias_time_constant_s") != nullptr) {
      o.bias_time_constant_s = positive3("bias_time_constant_s");
    }
    if (e->get("position_vote_gate_m") != nullptr) {
      o.position_vote_gate_m = positive3("position_vote_gate_m");
    }
    if (e->get("position_jump_gate_m") != nullptr) {
      o.position_jump_gate_m = positive(number(*e, "estimator", "position_jump_gate_m"),
                                        "estimator.position_jump_gate_m");
    }
  }
  if (const toml::table* m = optional_table(root, "model_error")) {
    only_keys(*m, "model_error", {"added_mass_factor", "damping_factor"});
    auto factor = [&](const char* key) {
      const double f = number(*m, "model_error", key, 1.0);
      if (!(f > 0.5 && f < 2.0)) {
        throw FieldError(join("model_error", key), "must be within (0.5, 2) (hull / model)");
      }
      return f;
    };
    sc.model_error.added_mass_factor = factor("added_mass_factor");
    sc.model_error.damping_factor = factor("damping_factor");
  }

  if (const toml::table* m = optional_table(root, "metrics")) {
    only_keys(*m, "metrics",
              {"settle_band_fraction", "cost_m_per_deg", "cost_thrust_weight_m2",
               "station_keeping_from_s"});
    sc.station_keeping_from_s = non_negative(number(*m, "metrics", "station_keeping_from_s", 60.0),
                                             "metrics.station_keeping_from_s");
    sc.settle_band_fraction = positive(number(*m, "metrics", "settle_band_fraction", 0.02),
                                       "metrics.settle_band_fraction");
    if (sc.settle_band_fraction >= 1.0) {
      throw FieldError("metrics.settle_band_fraction", "must be below 1");
    }
    sc.cost_m_per_rad =
        positive(number(*m, "metrics", "cost_m_per_deg", 1.0), "metrics.cost_m_per_deg") /
        kRadPerDeg;
    sc.cost_thrust_weight_m2 = non_negative(number(*m, "metrics", "cost_thrust_weight_m2", 100.0),
                                            "metrics.cost_thrust_weight_m2");
  }
  if (const toml::table* s = optional_table(root, "study")) {
    only_keys(*s, "study", {"figure", "condition"});
    sc.figure = text(*s, "study", "figure", "");
    const double c = number(*s, "study", "condition", 0.0);
    if (c != 0.0 && c != 1.0 && c != 2.0) {
      throw FieldError("study.condition", "must be 0, 1 or 2");
    }
    sc.condition = static_cast<int>(c);
  }
  return sc;
}

}  // namespace

namespace {

// Every kind in the order of to_string()'s doc: the firmware's rows between the host entries.
std::vector<ControllerKind> all_controller_kinds() {
  std::vector<ControllerKind> kinds{ControllerKind::kFirmwareDefault};
  for (std::size_t i = 0; i < app::kControllerCount; ++i) {
    kinds.push_back(firmware_kind(static_cast<app::ControllerKind>(i)));
  }
  kinds.push_back(ControllerKind::kIpoptPaperCost);
  kinds.push_back(ControllerKind::kIpoptLongHorizon);
  return kinds;
}

}  // namespace

const char* to_string(ControllerKind kind) {
  switch (kind.host) {
    case ControllerKind::Host::kFirmware:
      return app::is_builtin(kind.firmware) ? app::to_string(kind.firmware) : "?";
    case ControllerKind::Host::kFirmwareDefault:
      return "default";
    case ControllerKind::Host::kIpoptPaperCost:
      return "ipopt_paper_cost";
    case ControllerKind::Host::kIpoptLongHorizon:
      return "ipopt_long_horizon";
  }
  return "?";
}

bool parse_controller_kind(const std::string& name, ControllerKind& out) {
  for (ControllerKind k : all_controller_kinds()) {
    if (name == to_string(k)) {
      out = k;
      return true;
    }
  }
  return false;
}

bool uses_taylor_order(ControllerKind kind) {
  return kind.is_firmware() && std::string_view(to_string(kind)).starts_with("nmpc_");
}

std::string controller_kind_names() {
  std::string names;
  for (ControllerKind k : all_controller_kinds()) {
    names += (names.empty() ? "" : ", ") + std::string(to_string(k));
  }
  return names;
}

plant::LoadResult<SilScenario> load_sil_scenario(const std::string& path,
                                                 const std::vector<FieldOverride>& overrides,
                                                 const std::string& vessel_dir) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    return plant::io::parse_error(path, e);
  }
  for (const FieldOverride& o : overrides) {
    const std::size_t dot = o.field.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == o.field.size() ||
        o.field.find('.', dot + 1) != std::string::npos) {
      return plant::LoadError{path, o.field, "override: expected table.key"};
    }
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + o.value);
    } catch (const toml::parse_error& e) {
      // The value was parsed as "v = VALUE": its column 1 is column 5 there.
      const toml::source_position p = e.source().begin;
      const std::string at =
          p.column > 4 ? " at column " + std::to_string(p.column - 4) : std::string{};
      return plant::LoadError{
          path, o.field,
          "override value '" + o.value + "'" + at + ": " + std::string(e.description())};
    }
    const std::string table = o.field.substr(0, dot);
    const std::string key = o.field.substr(dot + 1);
    if (root.get(table) == nullptr) {
      root.insert(table, toml::table{});
    }
    toml::table* t = root.get(table)->as_table();
    if (t == nullptr) {
      return plant::LoadError{path, o.field, "override: not a table"};
    }
    t->insert_or_assign(key, *parsed.get("v"));
  }
  if (!vessel_dir.empty()) {
    root.insert_or_assign("vessel", std::filesystem::absolute(vessel_dir).string());
  }
  try {
    return parse(root, path);
  } catch (const FieldError& e) {
    return plant::io::load_error(path, root, e);
  }
}

}  // namespace dp::sil
