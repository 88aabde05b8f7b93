#include "plant/thrusters/thruster_loader.hpp"

#include <set>

namespace dp::plant {
namespace {

using io::child_path;
using io::index_path;

std::vector<ThrusterSpec> parse(const io::Json& doc) {
  const std::string format = io::string(doc, "format", "");
  if (format != "dp-plant thrusters 1") {
    throw FieldError("format", "expected \"dp-plant thrusters 1\", got \"" + format + "\"");
  }
  const io::Json& list = io::require(doc, "thrusters", "");
  if (!list.is_array() || list.empty()) throw FieldError("thrusters", "expected a non-empty array");
  std::vector<ThrusterSpec> out;
  std::set<std::string> ids;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string p = index_path("thrusters", k);
    const io::Json& t = list[k];
    ThrusterSpec s;
    s.id = io::string(t, "id", p);
    if (!ids.insert(s.id).second) throw FieldError(child_path(p, "id"), "duplicate id " + s.id);
    io::string(t, "source", p);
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
    s.position_m = io::as_vector3(io::require(t, "position_m", p), child_path(p, "position_m"));
    s.max_forward_thrust_N =
        io::require_positive(io::number(t, "max_forward_thrust_N", p), p + ".max_forward_thrust_N");
    s.max_reverse_thrust_N = io::require_non_negative(io::number(t, "max_reverse_thrust_N", p),
                                                      p + ".max_reverse_thrust_N");
    s.time_constant_s =
        io::require_positive(io::number(t, "time_constant_s", p), p + ".time_constant_s");
    s.thrust_rate_limit_N_s = io::require_positive(io::number(t, "thrust_rate_limit_N_s", p),
                                                   p + ".thrust_rate_limit_N_s");
    if (s.type == ThrusterType::kAzimuth) {
      s.azimuth_slew_rate_rad_s = io::require_positive(io::number(t, "azimuth_slew_rate_deg_s", p),
                                                       p + ".azimuth_slew_rate_deg_s") *
                                  kDegToRad;
      s.initial_azimuth_rad = io::number(t, "initial_azimuth_deg", p) * kDegToRad;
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
