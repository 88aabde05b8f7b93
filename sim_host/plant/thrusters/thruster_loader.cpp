#include "sim_host/plant/thrusters/thruster_loader.hpp"

#include <cmath>
#include <set>

namespace dp::plant {
namespace {

using io::child_path;
using io::index_path;

constexpr const char* kFormat = "dp thruster layout 1";

// A sourced number {"value": x, "source": "..."}.
double value(const io::Json& t, const std::string& key, const std::string& p) {
  return io::as_number(io::sourced(t, key, p), child_path(child_path(p, key), "value"));
}

std::vector<ThrusterSpec> parse(const io::Json& doc) {
  const std::string format = io::string(doc, "format", "");
  if (format != kFormat) {
    throw FieldError("format", std::string("expected \"") + kFormat + "\", got \"" + format + "\"");
  }
  const io::Json& list = io::require(doc, "thrusters", "");
  if (!list.is_array() || list.empty()) {
    throw FieldError("thrusters", "expected a non-empty array");
  }
  std::vector<ThrusterSpec> out;
  std::set<std::string> ids;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string p = index_path("thrusters", k);
    const io::Json& t = list[k];
    ThrusterSpec s;
    s.id = io::string(t, "id", p);
    if (!ids.insert(s.id).second) {
      throw FieldError(child_path(p, "id"), "duplicate id " + s.id);
    }
    const std::string type = io::string(t, "type", p);
    if (type == "tunnel") {
      s.type = ThrusterType::kTunnel;
    } else if (type == "main_propeller") {
      s.type = ThrusterType::kMainPropeller;
    } else if (type == "azimuth") {
      s.type = ThrusterType::kAzimuth;
    } else {
      throw FieldError(child_path(p, "type"),
                       "unknown type \"" + type + "\" (tunnel, main_propeller, azimuth)");
    }
    s.position_m = Vector3(value(t, "x_m", p), value(t, "y_m", p), value(t, "z_m", p));
    const double direction = value(t, "direction_rad", p);
    const double fixed = s.type == ThrusterType::kTunnel ? 0.5 * kPi : 0.0;
    if (s.type != ThrusterType::kAzimuth && std::fabs(direction - fixed) > 1e-9) {
      throw FieldError(child_path(p, "direction_rad"),
                       std::string("the plant models ") +
                           (s.type == ThrusterType::kTunnel ? "tunnels along +y (pi/2)"
                                                            : "main propellers along +x (0)") +
                           ", got " + std::to_string(direction));
    }
    const double min_thrust = value(t, "min_thrust_N", p);
    s.max_forward_thrust_N = io::require_positive(value(t, "max_thrust_N", p), p + ".max_thrust_N");
    if (min_thrust > 0.0) {
      throw FieldError(
          p + ".min_thrust_N",
          "must not be positive (the range must contain 0), got " + std::to_string(min_thrust));
    }
    s.max_reverse_thrust_N = -min_thrust;
    if (s.type == ThrusterType::kAzimuth && s.max_reverse_thrust_N != 0.0) {
      throw FieldError(p + ".min_thrust_N", "an azimuth turns rather than reverses: must be 0");
    }
    s.time_constant_s =
        io::require_positive(value(t, "time_constant_s", p), p + ".time_constant_s");
    s.thrust_rate_limit_N_s =
        io::require_positive(value(t, "rate_N_per_s", p), p + ".rate_N_per_s");
    if (s.type == ThrusterType::kAzimuth) {
      s.azimuth_slew_rate_rad_s =
          io::require_positive(value(t, "slew_rad_per_s", p), p + ".slew_rad_per_s");
      s.initial_azimuth_rad = direction;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace

LoadResult<std::vector<ThrusterSpec>> parse_thrusters(const io::Json& doc,
                                                      const std::string& file) {
  try {
    return parse(doc);
  } catch (const FieldError& e) {
    return LoadError{file, e.field(), e.reason()};
  }
}

LoadResult<std::vector<ThrusterSpec>> load_thrusters(const std::string& path) {
  try {
    return parse_thrusters(io::parse_json_file(path), path);
  } catch (const FieldError& e) {
    return LoadError{path, e.field(), e.reason()};
  }
}

}  // namespace dp::plant
