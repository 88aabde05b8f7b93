#include "sim_host/plant/scenario/scenario.hpp"

#include <toml++/toml.h>
#include <filesystem>

#include "sim_host/plant/io/toml_fields.hpp"
#include "sim_host/plant/sensors/sensor_config.hpp"
#include "sim_host/plant/thrusters/thruster_loader.hpp"
#include "sim_host/plant/vessel/vessel_loader.hpp"

namespace dp::plant {
namespace {

using io::non_negative;
using io::only_keys;
using io::optional_table;
using io::positive;
using io::required_table;

using io::join;
using io::number;
using io::text;

const toml::table* table_at(const toml::array& a, std::size_t k) {
  const toml::node* n = a.get(k);
  return n == nullptr ? nullptr : n->as_table();
}

template <class T>
T take(LoadResult<T> r) {
  if (!r.ok()) {
    // A referenced data file is refused with its own file name in the message.
    throw FieldError("files", r.error().message());
  }
  return std::move(r).value();
}

void read_environment(const toml::table& root, EnvironmentConditions& env) {
  if (const toml::table* w = optional_table(root, "wind")) {
    only_keys(*w, "wind", {"speed_m_s", "from_deg", "gust", "gust_components"});
    env.wind.mean_speed_m_s = non_negative(number(*w, "wind", "speed_m_s"), "wind.speed_m_s");
    env.wind.from_direction_rad = number(*w, "wind", "from_deg") * kRadPerDeg;
    const std::string gust = text(*w, "wind", "gust", "none");
    if (gust == "none") {
      env.wind.gust = GustSpectrum::kNone;
    } else if (gust == "norsok") {
      env.wind.gust = GustSpectrum::kNorsok;
    } else if (gust == "harris") {
      env.wind.gust = GustSpectrum::kHarris;
    } else {
      throw FieldError("wind.gust",
                       "unknown gust spectrum \"" + gust + "\" (none, norsok, harris)");
    }
    env.wind.gust_components = static_cast<int>(
        positive(number(*w, "wind", "gust_components", 60.0), "wind.gust_components"));
  }
  if (const toml::table* s = optional_table(root, "waves")) {
    only_keys(
        *s, "waves",
        {"spectrum", "hs_m", "tp_s", "gamma", "from_deg", "spreading_s", "components", "drift"});
    const std::string spec = text(*s, "waves", "spectrum");
    auto& sea = env.sea;
    if (spec == "none") {
      sea.spectrum.type = WaveSpectrumType::kNone;
    } else if (spec == "jonswap") {
      sea.spectrum.type = WaveSpectrumType::kJonswap;
    } else if (spec == "pm") {
      sea.spectrum.type = WaveSpectrumType::kPiersonMoskowitz;
    } else {
      throw FieldError("waves.spectrum", "unknown spectrum \"" + spec + "\" (none, jonswap, pm)");
    }
    if (sea.spectrum.type != WaveSpectrumType::kNone) {
      sea.spectrum.significant_height_m = non_negative(number(*s, "waves", "hs_m"), "waves.hs_m");
      sea.spectrum.peak_period_s = positive(number(*s, "waves", "tp_s"), "waves.tp_s");
      sea.spectrum.gamma = number(*s, "waves", "gamma", 3.3);
      if (sea.spectrum.gamma < 1.0 || sea.spectrum.gamma > 7.0) {
        throw FieldError("waves.gamma", "must be within 1..7 (DNV-RP-C205)");
      }
      sea.from_direction_rad = number(*s, "waves", "from_deg") * kRadPerDeg;
      sea.spreading_exponent_s =
          non_negative(number(*s, "waves", "spreading_s", 0.0), "waves.spreading_s");
      sea.components =
          static_cast<int>(positive(number(*s, "waves", "components", 100.0), "waves.components"));
      const std::string drift = text(*s, "waves", "drift", "mean");
      if (drift == "none") {
        sea.drift = WaveDriftMode::kNone;
      } else if (drift == "mean") {
        sea.drift = WaveDriftMode::kMean;
      } else if (drift == "newman") {
        sea.drift = WaveDriftMode::kNewman;
      } else {
        throw FieldError("waves.drift",
                         "unknown drift model \"" + drift + "\" (none, mean, newman)");
      }
    }
  }
  if (const toml::table* c = optional_table(root, "current")) {
    only_keys(*c, "current",
              {"speed_m_s", "to_deg", "variation", "time_constant_s", "speed_std_m_s",
               "direction_std_deg"});
    auto& cur = env.current;
    cur.speed_m_s = non_negative(number(*c, "current", "speed_m_s"), "current.speed_m_s");
    cur.to_direction_rad = number(*c, "current", "to_deg") * kRadPerDeg;
    const std::string var = text(*c, "current", "variation", "constant");
    if (var == "constant") {
      cur.variation = CurrentVariation::kConstant;
    } else if (var == "gauss_markov") {
      cur.variation = CurrentVariation::kGaussMarkov;
      cur.time_constant_s =
          positive(number(*c, "current", "time_constant_s"), "current.time_constant_s");
      cur.speed_std_m_s =
          non_negative(number(*c, "current", "speed_std_m_s"), "current.speed_std_m_s");
      cur.direction_std_rad =
          non_negative(number(*c, "current", "direction_std_deg"), "current.direction_std_deg") *
          kRadPerDeg;
    } else {
      throw FieldError("current.variation",
                       "unknown variation \"" + var + "\" (constant, gauss_markov)");
    }
  }
}

std::vector<ThrustScheduleEntry> read_schedule(const toml::table& root,
                                               const std::vector<ThrusterSpec>& thrusters) {
  std::vector<ThrustScheduleEntry> out;
  const toml::table* thrust = optional_table(root, "thrust");
  if (thrust == nullptr) {
    out.push_back({0.0, std::vector<ThrusterDemand>(thrusters.size()), Vector6::Zero()});
    return out;
  }
  only_keys(*thrust, "thrust", {"schedule"});
  const toml::node* sched = thrust->get("schedule");
  if (sched == nullptr) {
    throw FieldError("thrust.schedule", "missing field");
  }
  const toml::array* arr = sched->as_array();
  if (arr == nullptr || arr->empty()) {
    throw FieldError("thrust.schedule", "expected a non-empty array of tables");
  }
  for (std::size_t k = 0; k < arr->size(); ++k) {
    const std::string p = "thrust.schedule[" + std::to_string(k) + "]";
    const toml::table* e = table_at(*arr, k);
    if (e == nullptr) {
      throw FieldError(p, "expected a table");
    }
    only_keys(*e, p, {"time_s", "generalised_force_N", "thrusters"});
    ThrustScheduleEntry entry;
    entry.time_s = non_negative(number(*e, p, "time_s"), p + ".time_s");
    if (k == 0 && entry.time_s != 0.0) {
      throw FieldError(p + ".time_s", "first entry must be at 0");
    }
    if (k > 0 && !(entry.time_s > out.back().time_s)) {
      throw FieldError(p + ".time_s", "times must be ascending");
    }
    entry.demands.assign(thrusters.size(), ThrusterDemand{});
    for (std::size_t t = 0; t < thrusters.size(); ++t) {
      entry.demands[t].azimuth_rad = thrusters[t].initial_azimuth_rad;
    }
    if (const toml::node* g = e->get("generalised_force_N")) {
      const toml::array* ga = g->as_array();
      if (ga == nullptr || ga->size() != 6) {
        throw FieldError(p + ".generalised_force_N", "expected 6 numbers [X Y Z K M N] (N, N m)");
      }
      for (std::size_t i = 0; i < 6; ++i) {
        const toml::node* v = ga->get(i);
        if (v == nullptr) {
          throw FieldError(p + ".generalised_force_N", "expected numbers");
        }
        if (const auto* iv = v->as_integer()) {
          entry.generalised_force_N[static_cast<Eigen::Index>(i)] = static_cast<double>(iv->get());
        } else if (const auto* fv = v->as_floating_point()) {
          entry.generalised_force_N[static_cast<Eigen::Index>(i)] = fv->get();
        } else {
          throw FieldError(p + ".generalised_force_N", "expected numbers");
        }
      }
    }
    if (const toml::node* d = e->get("thrusters")) {
      const toml::array* da = d->as_array();
      if (da == nullptr) {
        throw FieldError(p + ".thrusters", "expected an array of tables");
      }
      for (std::size_t i = 0; i < da->size(); ++i) {
        const std::string pd = p + ".thrusters[" + std::to_string(i) + "]";
        const toml::table* dt = table_at(*da, i);
        if (dt == nullptr) {
          throw FieldError(pd, "expected a table");
        }
        only_keys(*dt, pd, {"id", "thrust_N", "azimuth_deg"});
        const std::string id = text(*dt, pd, "id");
        std::size_t idx = thrusters.size();
        for (std::size_t t = 0; t < thrusters.size(); ++t) {
          if (thrusters[t].id == id) {
            idx = t;
          }
        }
        if (idx == thrusters.size()) {
          throw FieldError(pd + ".id", "no thruster \"" + id + "\"");
        }
        entry.demands[idx].thrust_N = number(*dt, pd, "thrust_N");
        entry.demands[idx].azimuth_rad =
            number(*dt, pd, "azimuth_deg", thrusters[idx].initial_azimuth_rad * kDegPerRad) *
            kRadPerDeg;
      }
    }
    out.push_back(std::move(entry));
  }
  return out;
}

Scenario parse(const toml::table& root, const std::string& path) {
  Scenario sc;
  sc.file = path;
  const std::string format = text(root, "", "format");
  if (format != "dp-plant scenario 1") {
    throw FieldError("format", "expected \"dp-plant scenario 1\", got \"" + format + "\"");
  }
  // A typo is refused, never ignored (issue 19): every table lists the keys it reads.
  only_keys(root, "",
            {"format", "files", "simulation", "initial", "wind", "waves", "current", "thrust"});
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  const toml::table& files = required_table(root, "files");
  only_keys(files, "files", {"vessel", "thrusters", "sensors"});
  auto resolve = [&](const std::string& key) {
    return (base / text(files, "files", key)).string();
  };
  sc.plant.vessel = take(load_vessel(resolve("vessel")));
  sc.plant.thrusters = take(load_thrusters(resolve("thrusters")));
  sc.plant.sensors = take(load_sensor_config(resolve("sensors")));

  const toml::table& sim = required_table(root, "simulation");
  only_keys(sim, "simulation",
            {"duration_s", "step_s", "seed", "output_interval_s", "two_time_scale",
             "low_frequency_filter_rad_s"});
  sc.duration_s = positive(number(sim, "simulation", "duration_s"), "simulation.duration_s");
  sc.plant.step_s =
      positive(number(sim, "simulation", "step_s", kDefaultStepS), "simulation.step_s");
  if (sc.plant.step_s > 0.2) {
    throw FieldError("simulation.step_s", "at most 0.2 s for RK4 accuracy");
  }
  const double seed = non_negative(number(sim, "simulation", "seed"), "simulation.seed");
  sc.plant.seed = static_cast<std::uint64_t>(seed);
  sc.output_interval_s =
      positive(number(sim, "simulation", "output_interval_s", 1.0), "simulation.output_interval_s");
  // Two-time-scale wave and viscous loads (plant.hpp, PlantConfig): both options together, as
  // the load bookkeeping needs them (tests/unit/capability/load_balance_test.cpp).
  if (const toml::node* tts = sim.get("two_time_scale")) {
    const auto* b = tts->as_boolean();
    if (b == nullptr) {
      throw FieldError("simulation.two_time_scale", "expected true or false");
    }
    sc.plant.wave_loads_at_low_frequency_pose = b->get();
    sc.plant.low_frequency_viscous_loads = b->get();
  }
  sc.plant.low_frequency_filter_rad_s =
      positive(number(sim, "simulation", "low_frequency_filter_rad_s", 0.1),
               "simulation.low_frequency_filter_rad_s");

  if (const toml::table* init = optional_table(root, "initial")) {
    only_keys(*init, "initial",
              {"north_m", "east_m", "heading_deg", "surge_m_s", "sway_m_s", "yaw_rate_deg_s"});
    auto& e = sc.plant.initial.eta;
    e[kSurge] = number(*init, "initial", "north_m", 0.0);
    e[kSway] = number(*init, "initial", "east_m", 0.0);
    e[kYaw] = number(*init, "initial", "heading_deg", 0.0) * kRadPerDeg;
    auto& n = sc.plant.initial.nu;
    n[kSurge] = number(*init, "initial", "surge_m_s", 0.0);
    n[kSway] = number(*init, "initial", "sway_m_s", 0.0);
    n[kYaw] = number(*init, "initial", "yaw_rate_deg_s", 0.0) * kRadPerDeg;
  }
  read_environment(root, sc.plant.environment);
  sc.schedule = read_schedule(root, sc.plant.thrusters);
  return sc;
}

}  // namespace

LoadResult<Scenario> load_scenario(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    return io::parse_error(path, e);
  }
  try {
    return parse(root, path);
  } catch (const FieldError& e) {
    return io::load_error(path, root, e);
  }
}

const ThrustScheduleEntry& schedule_entry_at(const Scenario& sc, double t) {
  std::size_t k = 0;
  while (k + 1 < sc.schedule.size() && sc.schedule[k + 1].time_s <= t + 1e-9) {
    ++k;
  }
  return sc.schedule[k];
}

}  // namespace dp::plant
