#include "sim_host/tools/control_config.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

namespace dp::tools {
namespace {

using nlohmann::json;

json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) {
    throw std::runtime_error("cannot open " + path);
  }
  try {
    return json::parse(f);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

dp::Matrix3 matrix3(const json& j, const std::string& path, const char* key) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3) {
    throw std::runtime_error(path + ": field '" + key + "' must be a 3x3 array");
  }
  dp::Matrix3 m;
  for (int r = 0; r < 3; ++r) {
    const json& row = j[key][static_cast<std::size_t>(r)];
    if (!row.is_array() || row.size() != 3) {
      throw std::runtime_error(path + ": field '" + key + "' must be a 3x3 array");
    }
    for (int c = 0; c < 3; ++c) {
      m(r, c) = row[static_cast<std::size_t>(c)].get<double>();
    }
  }
  return m;
}

dp::Vector3 vector3(const json& j, const std::string& path, const char* key) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3) {
    throw std::runtime_error(path + ": field '" + key + "' must be an array of 3 numbers");
  }
  return dp::Vector3{j[key][0].get<double>(), j[key][1].get<double>(), j[key][2].get<double>()};
}

bool limits_from(const json& j, const char* key, control::ThrustLimits& out) {
  if (!j.contains(key)) {
    return false;
  }
  const json& l = j[key];
  out.max_abs = dp::Vector3{l.at("surge_N").get<double>(), l.at("sway_N").get<double>(),
                            l.at("yaw_Nm").get<double>()};
  return true;
}

}  // namespace

control::NmpcMode parse_mode(const std::string& s) {
  if (s == "paper") {
    return control::NmpcMode::kPaper;
  }
  if (s == "constrained") {
    return control::NmpcMode::kConstrained;
  }
  throw std::runtime_error("mode must be 'paper' or 'constrained', got '" + s + "'");
}

VesselData load_vessel(const std::string& path) {
  const json j = read_json(path);
  VesselData v;
  try {
    v.name = j.value("name", path);
    v.mass = matrix3(j, path, "M");
    v.damping = matrix3(j, path, "D");
    v.has_limits = limits_from(j, "seed_generalized_force_limits", v.limits);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return v;
}

NmpcConfig load_nmpc_config(const std::string& path) {
  const json j = read_json(path);
  NmpcConfig c;
  try {
    c.params.horizon_s = j.at("T_s").get<double>();
    c.params.lambda1 = j.at("lambda1").get<double>();
    c.params.lambda2 = j.at("lambda2").get<double>();
    c.params.lambda3 = j.at("lambda3").get<double>();
    if (j.contains("output_weight")) {
      c.params.output_weight = vector3(j, path, "output_weight");
    }
    c.params.mode = parse_mode(j.value("mode", std::string{"paper"}));
    c.order = j.value("taylor_order_N", 3);
    c.has_limits = limits_from(j, "generalized_force_limits", c.limits);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return c;
}

control::PidParams load_pid_config(const std::string& path) {
  const json j = read_json(path);
  control::PidParams p;
  p.natural_frequency_radps = vector3(j, path, "natural_frequency_radps");
  p.damping_ratio = vector3(j, path, "damping_ratio");
  p.ki_ratio = j.at("ki_ratio").get<double>();
  return p;
}

MoveScenarioData load_scenario(const std::string& path) {
  const json j = read_json(path);
  MoveScenarioData s;
  try {
    const dp::Vector3 start = vector3(j, path, "start_m_m_deg");
    const dp::Vector3 target = vector3(j, path, "target_m_m_deg");
    s.eta0 = dp::Vector3{start.x(), start.y(), start.z() * kRadPerDeg};
    s.eta_d = dp::Vector3{target.x(), target.y(), target.z() * kRadPerDeg};
    s.control_period_s = j.value("control_period_s", 0.1);
    s.duration_s = j.value("duration_s", 600.0);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return s;
}

}  // namespace dp::tools
