#include "firmware/vessel/vessel_package.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <numbers>
#include <string>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "firmware/allocation/allocator.hpp"
#include "firmware/app/address_book.hpp"
#include "firmware/app/controller_registry.hpp"
#include "firmware/app/sensor_registry.hpp"
#include "firmware/protocol/gnss_position_data.hpp"
#include "firmware/protocol/iso_address_claim.hpp"

namespace dp::vessel {

namespace {

using nlohmann::json;

constexpr std::size_t kMaxFileBytes = 4U << 20U;  // the largest file today is 12 kB

// Members a field object may have besides "value".
constexpr std::array<const char*, 4> kFieldMembers{"source", "unit", "note", "verification"};

// One file of the package being read: its parsed document and the first error.
class File {
 public:
  File(const char* dir, const char* name, PackageError& error) noexcept
      : dir_(dir), name_(name), error_(&error) {}

  /// Reads and parses the file. kIoError: cannot open or read; kInvalidArgument: not JSON or
  /// not an object.
  [[nodiscard]] Status open() {
    const std::string path = dir_ + "/" + name_;
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
      fail_file("cannot open the file (missing or unreadable)");
      return Status::kIoError;
    }
    std::string text;
    std::array<char, 4096> buf{};
    std::size_t n = 0U;
    bool too_big = false;
    while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0U) {
      text.append(buf.data(), n);
      if (text.size() > kMaxFileBytes) {
        too_big = true;
        break;
      }
    }
    const bool read_error = std::ferror(f) != 0;
    (void)std::fclose(f);
    if (read_error) {
      fail_file("read error");
      return Status::kIoError;
    }
    if (too_big) {
      fail_file("larger than 4 MiB");
      return Status::kInvalidArgument;
    }
    root_ = json::parse(text, nullptr, false);
    if (root_.is_discarded()) {
      fail_file("not valid JSON");
      return Status::kInvalidArgument;
    }
    if (!root_.is_object()) {
      fail_file("the top level must be an object");
      return Status::kInvalidArgument;
    }
    return Status::kOk;
  }

  [[nodiscard]] const json& root() const noexcept { return root_; }
  [[nodiscard]] bool ok() const noexcept { return ok_; }

  void fail(const std::string& field, const std::string& why) noexcept {
    if (ok_) {
      (void)std::snprintf(error_->data(), error_->size(), "vessel package '%s': %s: field '%s': %s",
                          dir_.c_str(), name_.c_str(), field.c_str(), why.c_str());
    }
    ok_ = false;
  }

  void fail_file(const char* why) noexcept {
    if (ok_) {
      (void)std::snprintf(error_->data(), error_->size(), "vessel package '%s': %s: %s",
                          dir_.c_str(), name_.c_str(), why);
    }
    ok_ = false;
  }

  /// Refuses members of `obj` not in `names` (a typo must not fall back to a default).
  void only(const json& obj, const std::string& path, std::initializer_list<const char*> names) {
    for (const auto& item : obj.items()) {
      bool found = false;
      for (const char* n : names) {
        found = found || item.key() == n;
      }
      if (!found) {
        fail(join(path, item.key()), "unknown field");
        return;
      }
    }
  }

  /// The value of obj[key] (unwrapping {"value": ..., "source": ..., "unit": ...}); nullptr and
  /// an error if absent. A "unit" member, when given, must be `unit`.
  const json* get(const json& obj, const std::string& path, const char* key, const char* unit) {
    const std::string field = join(path, key);
    const auto it = obj.find(key);
    if (it == obj.end()) {
      fail(field, "missing");
      return nullptr;
    }
    if (!it->is_object()) {
      return &*it;
    }
    const auto v = it->find("value");
    if (v == it->end()) {
      return &*it;  // a documented object (e.g. generalized_force_limits): the caller reads it
    }
    for (const auto& m : it->items()) {
      bool known = m.key() == "value";
      for (const char* k : kFieldMembers) {
        known = known || m.key() == k;
      }
      if (!known) {
        fail(join(field, m.key()), "unknown member of a field (value, source, unit, note)");
        return nullptr;
      }
    }
    const auto u = it->find("unit");
    if (u != it->end() && unit != nullptr) {
      if (!u->is_string() || u->get_ref<const std::string&>() != unit) {
        const std::string given = u->is_string() ? u->get<std::string>() : u->dump();
        fail(field, "unknown unit '" + given + "' (expected '" + unit + "')");
        return nullptr;
      }
    }
    return &*v;
  }

  /// A finite number in [lo, hi].
  bool number(const json& obj, const std::string& path, const char* key, const char* unit,
              double lo, double hi, double& out) {
    const json* v = get(obj, path, key, unit);
    return v != nullptr && number_value(*v, join(path, key), lo, hi, out);
  }

  bool number_value(const json& v, const std::string& field, double lo, double hi, double& out) {
    if (!v.is_number()) {
      fail(field, "expected a number");
      return false;
    }
    const double d = v.get<double>();
    if (!std::isfinite(d) || d < lo || d > hi) {
      fail(field, range_text(d, lo, hi));
      return false;
    }
    out = d;
    return true;
  }

  bool integer(const json& obj, const std::string& path, const char* key, long long lo,
               long long hi, long long& out) {
    const json* v = get(obj, path, key, nullptr);
    if (v == nullptr) {
      return false;
    }
    const bool whole = v->is_number_integer() ||
                       (v->is_number_float() && std::floor(v->get<double>()) == v->get<double>() &&
                        std::fabs(v->get<double>()) < 1e15);
    if (!whole) {
      fail(join(path, key), "expected a whole number");
      return false;
    }
    const auto n =
        v->is_number_integer() ? v->get<long long>() : static_cast<long long>(v->get<double>());
    if (n < lo || n > hi) {
      fail(join(path, key), "expected " + std::to_string(lo) + ".." + std::to_string(hi) +
                                ", got " + std::to_string(n));
      return false;
    }
    out = n;
    return true;
  }

  bool boolean(const json& obj, const std::string& path, const char* key, bool& out) {
    const json* v = get(obj, path, key, nullptr);
    if (v == nullptr) {
      return false;
    }
    if (!v->is_boolean()) {
      fail(join(path, key), "expected true or false");
      return false;
    }
    out = v->get<bool>();
    return true;
  }

  bool text(const json& obj, const std::string& path, const char* key, std::string& out) {
    const json* v = get(obj, path, key, nullptr);
    if (v == nullptr) {
      return false;
    }
    if (!v->is_string()) {
      fail(join(path, key), "expected a string");
      return false;
    }
    out = v->get<std::string>();
    return true;
  }

  /// An array of exactly n finite numbers in [lo, hi] (n = 0: any length up to out.size()).
  template <std::size_t Cap>
  bool numbers(const json& obj, const std::string& path, const char* key, const char* unit,
               std::size_t n, double lo, double hi, std::array<double, Cap>& out,
               std::size_t& count) {
    const json* v = get(obj, path, key, unit);
    if (v == nullptr) {
      return false;
    }
    const std::string field = join(path, key);
    if (!v->is_array() || (n > 0U && v->size() != n) || v->size() > Cap) {
      fail(field, n > 0U ? "expected an array of " + std::to_string(n) + " numbers"
                         : "expected an array of at most " + std::to_string(Cap) + " numbers");
      return false;
    }
    for (std::size_t i = 0U; i < v->size(); ++i) {
      if (!number_value((*v)[i], field + "[" + std::to_string(i) + "]", lo, hi, out[i])) {
        return false;
      }
    }
    count = v->size();
    return true;
  }

  bool vector3(const json& obj, const std::string& path, const char* key, const char* unit,
               double lo, double hi, dp::Vector3& out) {
    std::array<double, 3> a{};
    std::size_t n = 0U;
    if (!numbers(obj, path, key, unit, 3U, lo, hi, a, n)) {
      return false;
    }
    out = dp::Vector3{a[0], a[1], a[2]};
    return true;
  }

  /// A 3x3 matrix given as three rows of three finite numbers.
  bool matrix3(const json& obj, const std::string& path, const char* key, dp::Matrix3& out) {
    const json* v = get(obj, path, key, nullptr);
    if (v == nullptr) {
      return false;
    }
    const std::string field = join(path, key);
    if (!v->is_array() || v->size() != 3U) {
      fail(field, "expected 3 rows of 3 numbers");
      return false;
    }
    for (std::size_t i = 0U; i < 3U; ++i) {
      const json& row = (*v)[i];
      if (!row.is_array() || row.size() != 3U) {
        fail(field + "[" + std::to_string(i) + "]", "expected a row of 3 numbers");
        return false;
      }
      for (std::size_t j = 0U; j < 3U; ++j) {
        double d = 0.0;
        if (!number_value(row[j], field + "[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                          -1e300, 1e300, d)) {
          return false;
        }
        out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = d;
      }
    }
    return true;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  static std::string range_text(double d, double lo, double hi) {
    std::array<char, 160> t{};
    if (!std::isfinite(d)) {
      (void)std::snprintf(t.data(), t.size(), "expected a finite number");
    } else if (lo <= -1e300) {
      (void)std::snprintf(t.data(), t.size(), "%g is out of range: expected at most %g", d, hi);
    } else if (hi >= 1e300) {
      (void)std::snprintf(t.data(), t.size(), "%g is out of range: expected at least %g", d, lo);
    } else {
      (void)std::snprintf(t.data(), t.size(), "%g is out of range: expected %g..%g", d, lo, hi);
    }
    return t.data();
  }

  std::string dir_;
  std::string name_;
  PackageError* error_;
  json root_;
  bool ok_{true};
};

constexpr double kBig = 1e300;

std::string num(double v) {
  std::array<char, 32> t{};
  (void)std::snprintf(t.data(), t.size(), "%g", v);
  return t.data();
}

// --- package.json ---------------------------------------------------------------------------
Status read_package(File& f, VesselIdentity& id) {
  const json& r = f.root();
  f.only(r, "", {"format", "name", "description", "conventions", "length_overall_m", "beam_m"});
  std::string format;
  std::string name;
  if (f.text(r, "", "format", format) && format != kPackageFormat) {
    f.fail("format", "'" + format + "', expected '" + kPackageFormat + "'");
  }
  if (f.text(r, "", "name", name) && (name.empty() || name.size() >= id.name.size())) {
    f.fail("name", "expected 1..63 characters");
  }
  (void)f.number(r, "", "length_overall_m", "m", 1.0, 500.0, id.length_overall_m);
  (void)f.number(r, "", "beam_m", "m", 0.5, 150.0, id.beam_m);
  if (!f.ok()) {
    return Status::kInvalidArgument;
  }
  id.name.fill('\0');
  std::memcpy(id.name.data(), name.data(), name.size());
  return Status::kOk;
}

// --- control_model.json -----------------------------------------------------------------------
Status read_control_model(File& f, app::DpNodeConfig& n) {
  const json& r = f.root();
  f.only(r, "",
         {"name", "source", "verification", "units", "L_m", "mass_kg", "M", "D", "seed_particulars",
          "seed_generalized_force_limits", "seed_controller"});
  double mass = 0.0;
  double length = 0.0;
  if (f.number(r, "", "mass_kg", "kg", -kBig, kBig, mass) && !(mass > 0.0)) {
    f.fail("mass_kg", "the mass must be > 0");
  }
  (void)f.number(r, "", "L_m", "m", 1.0, 500.0, length);
  dp::Matrix3 m = dp::Matrix3::Zero();
  dp::Matrix3 d = dp::Matrix3::Zero();
  if (f.matrix3(r, "", "M", m)) {
    const double asym = (m - m.transpose()).cwiseAbs().maxCoeff();
    const Eigen::SelfAdjointEigenSolver<dp::Matrix3> eig(0.5 * (m + m.transpose()));
    if (asym > 1e-9 * m.cwiseAbs().maxCoeff()) {
      f.fail("M", "the mass matrix must be symmetric");
    } else if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0)) {
      f.fail("M", "the mass matrix must be positive definite");
    }
  }
  if (f.matrix3(r, "", "D", d)) {
    const Eigen::SelfAdjointEigenSolver<dp::Matrix3> eig(0.5 * (d + d.transpose()));
    if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() < 0.0) {
      f.fail("D", "the damping must be dissipative (D + D^T positive semi-definite)");
    }
  }
  if (!f.ok()) {
    return Status::kInvalidArgument;
  }
  n.model_mass = m;
  n.model_damping = d;
  n.estimator.observer.mass = m;  // the observer runs the same low-frequency model
  n.estimator.observer.damping = d;
  return Status::kOk;
}

// --- controller.json, pid.json ---------------------------------------------------------------
Status read_limits(File& f, const json& r, const char* key, control::ThrustLimits& out) {
  const json* v = f.get(r, "", key, nullptr);
  if (v == nullptr) {
    return Status::kInvalidArgument;
  }
  if (!v->is_object()) {
    f.fail(key, "expected {\"surge_N\": .., \"sway_N\": .., \"yaw_Nm\": ..}");
    return Status::kInvalidArgument;
  }
  f.only(*v, key, {"surge_N", "sway_N", "yaw_Nm"});
  dp::Vector3 l = dp::Vector3::Zero();
  (void)f.number(*v, key, "surge_N", "N", 1.0, kBig, l.x());
  (void)f.number(*v, key, "sway_N", "N", 1.0, kBig, l.y());
  (void)f.number(*v, key, "yaw_Nm", "N m", 1.0, kBig, l.z());
  if (!f.ok()) {
    return Status::kInvalidArgument;
  }
  out.max_abs = l;
  return Status::kOk;
}

Status read_controller(File& f, app::DpNodeConfig& n) {
  const json& r = f.root();
  f.only(r, "",
         {"name", "source", "controller", "mode", "taylor_order_N", "T_s", "axis_horizon_s",
          "axis_horizon_units", "lambda1", "lambda2", "lambda3", "output_weight",
          "output_weight_units", "demand_filter_time_constant_s", "demand_filter_units",
          "generalized_force_limits", "limits_source", "tuning_record"});
  std::string law;
  std::string mode;
  if (f.text(r, "", "controller", law) && law != "nmpc") {
    f.fail("controller", "'" + law + "', expected 'nmpc' (the PID fallback is pid.json)");
  }
  if (f.text(r, "", "mode", mode) && mode != "paper" && mode != "constrained") {
    f.fail("mode", "'" + mode + "', expected 'paper' or 'constrained'");
  }
  long long order = 0;
  (void)f.integer(r, "", "taylor_order_N", 3, 3, order);  // DpNode runs the order-3 law
  control::NmpcParams p = n.nmpc;
  (void)f.number(r, "", "T_s", "s", 0.1, 600.0, p.horizon_s);
  (void)f.vector3(r, "", "axis_horizon_s", "s", 0.0, 600.0, p.axis_horizon_s);
  (void)f.number(r, "", "lambda1", nullptr, 0.0, kBig, p.lambda1);
  (void)f.number(r, "", "lambda2", nullptr, 1e-300, kBig, p.lambda2);
  (void)f.number(r, "", "lambda3", nullptr, 0.0, kBig, p.lambda3);
  (void)f.vector3(r, "", "output_weight", nullptr, 1e-300, kBig, p.output_weight);
  dp::Vector3 filter = dp::Vector3::Zero();
  (void)f.vector3(r, "", "demand_filter_time_constant_s", "s", 0.0, 600.0, filter);
  control::ThrustLimits limits;
  if (read_limits(f, r, "generalized_force_limits", limits) != Status::kOk || !f.ok()) {
    return Status::kInvalidArgument;
  }
  n.controller_kind = mode == "paper" ? app::builtin_controller("nmpc_paper")
                                      : app::builtin_controller("nmpc_constrained");
  n.nmpc = p;
  n.demand_filter_time_constant_s = filter;
  n.limits = limits;
  return Status::kOk;
}

Status read_pid(File& f, app::DpNodeConfig& n) {
  const json& r = f.root();
  f.only(r, "",
         {"name", "source", "controller", "natural_frequency_radps", "damping_ratio", "ki_ratio"});
  std::string law;
  if (f.text(r, "", "controller", law) && law != "pid") {
    f.fail("controller", "'" + law + "', expected 'pid'");
  }
  control::PidParams p = n.pid;
  (void)f.vector3(r, "", "natural_frequency_radps", "rad/s", 1e-6, 10.0, p.natural_frequency_radps);
  (void)f.vector3(r, "", "damping_ratio", nullptr, 1e-3, 10.0, p.damping_ratio);
  (void)f.number(r, "", "ki_ratio", nullptr, 0.0, 10.0, p.ki_ratio);
  if (!f.ok()) {
    return Status::kInvalidArgument;
  }
  n.pid = p;
  return Status::kOk;
}

// --- thrusters.json ---------------------------------------------------------------------------
Status read_thrusters(File& f, VesselIdentity& hull, allocation::AllocatorConfig& a) {
  const json& r = f.root();
  f.only(r, "", {"format", "name", "status", "design_basis", "conventions", "units", "thrusters"});
  std::string format;
  if (f.text(r, "", "format", format) && format != "dp thruster layout 1") {
    f.fail("format", "'" + format + "', expected 'dp thruster layout 1'");
  }
  const json* list = f.get(r, "", "thrusters", nullptr);
  if (list == nullptr || !f.ok()) {
    return Status::kInvalidArgument;
  }
  if (!list->is_array() || list->empty() || list->size() > dp::kMaxThrusters) {
    f.fail("thrusters",
           "expected an array of 1.." + std::to_string(dp::kMaxThrusters) + " thrusters");
    return Status::kInvalidArgument;
  }
  allocation::AllocatorConfig c = a;
  c.thruster_count = list->size();
  std::array<std::string, dp::kMaxThrusters> ids;
  std::array<std::string, dp::kMaxThrusters> groups;  // group k + 1's name
  std::size_t group_count = 0U;
  for (std::size_t k = 0U; k < list->size(); ++k) {
    const json& t = (*list)[k];
    const std::string p = "thrusters[" + std::to_string(k) + "]";
    if (!t.is_object()) {
      f.fail(p, "expected an object");
      return Status::kInvalidArgument;
    }
    f.only(t, p,
           {"id", "type", "x_m", "y_m", "z_m", "direction_rad", "min_thrust_N", "max_thrust_N",
            "rate_N_per_s", "time_constant_s", "slew_rad_per_s", "rated_power_W",
            "forbidden_sector", "failure_group"});
    allocation::ThrusterConfig& th = c.thrusters[k];
    std::string type;
    if (f.text(t, p, "id", ids[k])) {
      for (std::size_t j = 0U; j < k; ++j) {
        if (ids[j] == ids[k]) {
          f.fail(p + ".id", "'" + ids[k] + "' is also thrusters[" + std::to_string(j) + "]");
        }
      }
    }
    if (f.text(t, p, "type", type)) {
      if (type == "tunnel") {
        th.type = allocation::ThrusterType::kTunnel;
      } else if (type == "main_propeller") {
        th.type = allocation::ThrusterType::kMainPropeller;
      } else if (type == "azimuth") {
        th.type = allocation::ThrusterType::kAzimuth;
      } else {
        f.fail(p + ".type", "'" + type + "', expected 'tunnel', 'main_propeller' or 'azimuth'");
      }
    }
    const double half_l = 0.5 * hull.length_overall_m;
    const double half_b = 0.5 * hull.beam_m;
    if (f.number(t, p, "x_m", "m", -kBig, kBig, th.x_m) && std::fabs(th.x_m) > half_l) {
      f.fail(p + ".x_m", num(th.x_m) + " m is outside the hull (length " +
                             num(hull.length_overall_m) + " m in package.json: |x| <= L/2)");
    }
    if (f.number(t, p, "y_m", "m", -kBig, kBig, th.y_m) && std::fabs(th.y_m) > half_b) {
      f.fail(p + ".y_m", num(th.y_m) + " m is outside the hull (beam " + num(hull.beam_m) +
                             " m in package.json: |y| <= B/2)");
    }
    double z = 0.0;
    (void)f.number(t, p, "z_m", "m", -50.0, 50.0, z);
    (void)f.number(t, p, "direction_rad", "rad", -2.0 * std::numbers::pi, 2.0 * std::numbers::pi,
                   th.direction_rad);
    (void)f.number(t, p, "min_thrust_N", "N", -kBig, 0.0, th.min_thrust_N);
    (void)f.number(t, p, "max_thrust_N", "N", 1.0, kBig, th.max_thrust_N);
    (void)f.number(t, p, "rate_N_per_s", "N/s", 1e-6, kBig, th.rate_N_per_s);
    (void)f.number(t, p, "time_constant_s", "s", 1e-3, 600.0, th.time_constant_s);
    (void)f.number(t, p, "slew_rad_per_s", "rad/s", 0.0, 10.0, th.slew_rad_per_s);
    (void)f.number(t, p, "rated_power_W", "W", 1.0, kBig, th.rated_power_W);
    // Optional: the units that fail together (a switchboard, a bus segment), by name.
    th.failure_group = 0U;
    if (t.contains("failure_group")) {
      std::string g;
      if (f.text(t, p, "failure_group", g)) {
        if (g.empty() || g.size() >= hull.failure_group_names[0].size()) {
          f.fail(p + ".failure_group", "expected a name (a switchboard or bus segment) of 1.." +
                                           std::to_string(hull.failure_group_names[0].size() - 1U) +
                                           " characters");
        }
        std::size_t at = 0U;
        while (at < group_count && groups[at] != g) {
          ++at;
        }
        if (at == group_count) {
          groups[group_count++] = g;
        }
        th.failure_group = static_cast<std::uint8_t>(at + 1U);
      }
    }
    if (f.ok() && th.type == allocation::ThrusterType::kAzimuth && !(th.slew_rad_per_s > 0.0)) {
      f.fail(p + ".slew_rad_per_s", "an azimuth thruster needs a slew rate > 0");
    }
    const json* s = f.get(t, p, "forbidden_sector", nullptr);
    if (s == nullptr || !f.ok()) {
      return Status::kInvalidArgument;
    }
    const std::string sp = p + ".forbidden_sector";
    if (!s->is_object()) {
      f.fail(sp, "expected {\"count\": 0 or 1, \"start_rad\": .., \"end_rad\": ..}");
      return Status::kInvalidArgument;
    }
    f.only(*s, sp, {"count", "start_rad", "end_rad", "source"});
    long long count = 0;
    (void)f.integer(*s, sp, "count", 0, 1, count);
    allocation::ForbiddenSector sector;
    (void)f.number(*s, sp, "start_rad", "rad", -2.0 * std::numbers::pi, 2.0 * std::numbers::pi,
                   sector.start_rad);
    (void)f.number(*s, sp, "end_rad", "rad", -2.0 * std::numbers::pi, 2.0 * std::numbers::pi,
                   sector.end_rad);
    if (!f.ok()) {
      return Status::kInvalidArgument;
    }
    th.sector_count = static_cast<std::size_t>(count);
    th.sectors[0] = sector;
  }
  if (!f.ok()) {
    return Status::kInvalidArgument;
  }
  hull.failure_group_names = {};
  for (std::size_t g = 0U; g < group_count; ++g) {  // each name fits (checked above)
    std::copy(groups[g].begin(), groups[g].end(), hull.failure_group_names[g].begin());
  }
  hull.failure_group_count = group_count;
  a = c;
  return Status::kOk;
}

// --- allocation.json ----------------------------------------------------------------------------
Status read_allocation(File& f, allocation::AllocatorConfig& a) {
  const json& r = f.root();
  f.only(r, "",
         {"name", "control_period_s", "normalisation_surge_N", "normalisation_sway_N",
          "normalisation_yaw_Nm", "residual_eps_surge", "residual_eps_sway", "residual_eps_yaw",
          "max_iterations", "attainable_relative_residual", "consequence_relative_residual",
          "consequence_period_s", "azimuth_hold_ratio", "azimuth_hold_power_margin"});
  allocation::AllocatorConfig c = a;
  (void)f.number(r, "", "control_period_s", "s", 1e-3, 10.0, c.period_s);
  (void)f.number(r, "", "normalisation_surge_N", "N", 1.0, kBig, c.normalisation.x());
  (void)f.number(r, "", "normalisation_sway_N", "N", 1.0, kBig, c.normalisation.y());
  (void)f.number(r, "", "normalisation_yaw_Nm", "N m", 1.0, kBig, c.normalisation.z());
  (void)f.number(r, "", "residual_eps_surge", nullptr, 1e-300, 1.0, c.residual_eps.x());
  (void)f.number(r, "", "residual_eps_sway", nullptr, 1e-300, 1.0, c.residual_eps.y());
  (void)f.number(r, "", "residual_eps_yaw", nullptr, 1e-300, 1.0, c.residual_eps.z());
  long long iterations = 0;
  (void)f.integer(r, "", "max_iterations", 1, 1000, iterations);
  (void)f.number(r, "", "attainable_relative_residual", nullptr, 1e-300, 1.0,
                 c.attainable_relative_residual);
  (void)f.number(r, "", "consequence_relative_residual", nullptr, 1e-300, 1.0,
                 c.consequence_relative_residual);
  (void)f.number(r, "", "consequence_period_s", "s", 1e-3, 3600.0, c.consequence_period_s);
  (void)f.number(r, "", "azimuth_hold_ratio", nullptr, 0.0, 0.99, c.azimuth_hold_ratio);
  (void)f.number(r, "", "azimuth_hold_power_margin", nullptr, 0.0, 100.0,
                 c.azimuth_hold_power_margin);
  if (!f.ok()) {
    return Status::kInvalidArgument;
  }
  c.max_iterations = static_cast<int>(iterations);
  a = c;
  return Status::kOk;
}

// --- estimation.json ----------------------------------------------------------------------------
Status read_estimation(File& f, estimation::EstimatorConfig& e, const VesselIdentity& hull) {
  const json& r = f.root();
  f.only(r, "",
         {"name",
          "conventions",
          "period_s",
          "wave_peak_frequency_rad_s",
          "wave_damping_lambda",
          "notch_zeta",
          "cutoff_frequency_rad_s",
          "bias_time_constant_s",
          "k4_mass_normalised",
          "k3_over_k4",
          "use_fluid_memory_in_observer",
          "position_reference_count",
          "position_lever_arm_m",
          "position_sigma_m",
          "position_timeout_s",
          "position_range_m",
          "position_frozen_samples",
          "position_jump_gate_m",
          "position_vote_gate_m",
          "position_disagree_time_constant_s",
          "position_variance_gain",
          "reacquire_s",
          "position_hold_s",
          "heading_count",
          "heading_sigma_rad",
          "heading_timeout_s",
          "heading_frozen_samples",
          "heading_jump_gate_rad",
          "heading_vote_gate_rad",
          "heading_disagree_time_constant_s",
          "wind_feedforward_time_constant_s",
          "slow_fix_gain_exponent",
          "heading_kinematics_time_constant_s",
          "heading_kinematics_damping",
          "origin_lat_deg",
          "origin_lon_deg",
          "datum_follow_m",
          "fix_accepted_methods",
          "fix_max_hdop",
          "fix_nominal_hdop"});
  estimation::EstimatorConfig c = e;
  estimation::ObserverConfig& o = c.observer;
  double period = 0.0;
  double w0 = 0.0;
  double lambda = 0.0;
  double cutoff = 0.0;
  (void)f.number(r, "", "period_s", "s", 1e-3, 10.0, period);
  (void)f.number(r, "", "wave_peak_frequency_rad_s", "rad/s", 0.05, 10.0, w0);
  (void)f.number(r, "", "wave_damping_lambda", nullptr, 1e-4, 1.0, lambda);
  (void)f.number(r, "", "notch_zeta", nullptr, 1e-3, 10.0, o.notch_zeta);
  (void)f.number(r, "", "cutoff_frequency_rad_s", "rad/s", 1e-3, 100.0, cutoff);
  (void)f.vector3(r, "", "bias_time_constant_s", "s", 1e-3, 1e9, o.bias_time_constant_s);
  (void)f.vector3(r, "", "k4_mass_normalised", nullptr, 0.0, 100.0, o.k4_mass_normalised);
  (void)f.number(r, "", "k3_over_k4", nullptr, 0.0, 100.0, o.k3_over_k4);
  (void)f.boolean(r, "", "use_fluid_memory_in_observer", c.use_memory_in_observer);
  long long positions = 0;
  long long headings = 0;
  (void)f.integer(r, "", "position_reference_count", 1,
                  static_cast<long long>(estimation::kMaxReferences), positions);
  (void)f.integer(r, "", "heading_count", 1, static_cast<long long>(estimation::kMaxReferences),
                  headings);
  if (!f.ok()) {
    return Status::kInvalidArgument;
  }
  const auto np = static_cast<std::size_t>(positions);
  const auto nh = static_cast<std::size_t>(headings);
  // Lever arms: one row (x, y, z body, m) per position reference, inside the hull.
  const json* arms = f.get(r, "", "position_lever_arm_m", "m");
  if (arms == nullptr) {
    return Status::kInvalidArgument;
  }
  if (!arms->is_array() || arms->size() != np) {
    f.fail("position_lever_arm_m", "expected " + std::to_string(np) +
                                       " rows (position_reference_count), got " +
                                       std::to_string(arms->is_array() ? arms->size() : 0U));
    return Status::kInvalidArgument;
  }
  for (std::size_t k = 0U; k < np; ++k) {
    const std::string p = "position_lever_arm_m[" + std::to_string(k) + "]";
    const json& row = (*arms)[k];
    if (!row.is_array() || row.size() != 3U) {
      f.fail(p, "expected [x, y, z] in m");
      return Status::kInvalidArgument;
    }
    for (std::size_t i = 0U; i < 3U; ++i) {
      if (!f.number_value(row[i], p + "[" + std::to_string(i) + "]", -200.0, 200.0,
                          c.lever_arm_m[k](static_cast<Eigen::Index>(i)))) {
        return Status::kInvalidArgument;
      }
    }
    if (std::fabs(c.lever_arm_m[k].x()) > 0.5 * hull.length_overall_m ||
        std::fabs(c.lever_arm_m[k].y()) > 0.5 * hull.beam_m) {
      f.fail(p, "the antenna is outside the hull (package.json length_overall_m, beam_m)");
      return Status::kInvalidArgument;
    }
  }
  std::array<double, estimation::kMaxReferences> psigma{};
  std::array<double, estimation::kMaxReferences> pvote{};
  std::array<double, estimation::kMaxReferences> hsigma{};
  std::size_t got = 0U;
  (void)f.numbers(r, "", "position_sigma_m", "m", np, 1e-4, 1e3, psigma, got);
  (void)f.numbers(r, "", "position_vote_gate_m", "m", np, 1e-4, 1e4, pvote, got);
  (void)f.numbers(r, "", "heading_sigma_rad", "rad", nh, 1e-6, 1.0, hsigma, got);
  double ptimeout = 0.0;
  double range = 0.0;
  double pjump = 0.0;
  double gain = 0.0;
  double reacquire = 0.0;
  double htimeout = 0.0;
  double hjump = 0.0;
  double hvote = 0.0;
  long long pfrozen = 0;
  long long hfrozen = 0;
  (void)f.number(r, "", "position_timeout_s", "s", 1e-3, 600.0, ptimeout);
  (void)f.number(r, "", "position_range_m", "m", 1.0, 1e6, range);
  (void)f.integer(r, "", "position_frozen_samples", 2, 100000, pfrozen);
  (void)f.number(r, "", "position_jump_gate_m", "m", 1e-3, 1e4, pjump);
  (void)f.number(r, "", "position_variance_gain", nullptr, 1e-6, 1.0, gain);
  (void)f.number(r, "", "reacquire_s", "s", 1e-3, 600.0, reacquire);
  (void)f.number(r, "", "position_hold_s", "s", 0.0, 600.0, c.position_hold_s);
  (void)f.number(r, "", "heading_timeout_s", "s", 1e-3, 600.0, htimeout);
  (void)f.integer(r, "", "heading_frozen_samples", 2, 100000, hfrozen);
  (void)f.number(r, "", "heading_jump_gate_rad", "rad", 1e-6, std::numbers::pi, hjump);
  (void)f.number(r, "", "heading_vote_gate_rad", "rad", 1e-6, std::numbers::pi, hvote);
  double pdisagree = 0.0;
  double hdisagree = 0.0;
  (void)f.number(r, "", "position_disagree_time_constant_s", "s", 0.1, 600.0, pdisagree);
  (void)f.number(r, "", "heading_disagree_time_constant_s", "s", 0.1, 600.0, hdisagree);
  (void)f.number(r, "", "wind_feedforward_time_constant_s", "s", 0.0, 3600.0,
                 c.wind_feedforward_time_constant_s);
  (void)f.number(r, "", "slow_fix_gain_exponent", nullptr, 0.0, 1.0, c.slow_fix_gain_exponent);
  (void)f.number(r, "", "heading_kinematics_time_constant_s", "s", 0.0, 600.0,
                 c.heading_kinematics_time_constant_s);
  (void)f.number(r, "", "heading_kinematics_damping", nullptr, 0.3, 2.0,
                 c.heading_kinematics_damping);
  double lat = 0.0;
  double lon = 0.0;
  (void)f.number(r, "", "origin_lat_deg", "deg", -90.0, 90.0, lat);
  (void)f.number(r, "", "origin_lon_deg", "deg", -180.0, 180.0, lon);
  (void)f.number(r, "", "datum_follow_m", "m", 0.0, 2000.0, c.datum_follow_m);
  (void)f.number(r, "", "fix_max_hdop", nullptr, 0.0, 100.0, c.fix_quality.max_hdop);
  if (f.number(r, "", "fix_nominal_hdop", nullptr, 0.0, 100.0, c.fix_quality.nominal_hdop) &&
      c.fix_quality.nominal_hdop != 0.0 &&
      (c.fix_quality.nominal_hdop < 0.5 ||
       (c.fix_quality.max_hdop > 0.0 && c.fix_quality.nominal_hdop > c.fix_quality.max_hdop))) {
    f.fail("fix_nominal_hdop", "expected 0 (no weighting) or 0.5..fix_max_hdop");
  }
  // The GNSS fix methods (PGN 129029) a reference may use, by the protocol's names.
  if (const json* methods = f.get(r, "", "fix_accepted_methods", nullptr); methods != nullptr) {
    if (!methods->is_array() || methods->empty()) {
      f.fail("fix_accepted_methods", "expected a non-empty array of method names");
    } else {
      c.fix_quality.accepted_methods = 0U;
      for (std::size_t i = 0U; i < methods->size() && f.ok(); ++i) {
        const json& m = (*methods)[i];
        const std::string field = "fix_accepted_methods[" + std::to_string(i) + "]";
        protocol::GnssMethod method{};
        if (!m.is_string() ||
            !protocol::gnss_method_from_string(m.get_ref<const std::string&>().c_str(), method)) {
          f.fail(field, "unknown method " + m.dump() + " (" + protocol::kGnssMethodNames + ")");
        } else {
          c.fix_quality.accepted_methods |=
              static_cast<std::uint16_t>(1U << static_cast<unsigned>(method));
        }
      }
    }
  }
  if (f.ok() && c.datum_follow_m > 0.0 && c.datum_follow_m < 100.0) {
    f.fail("datum_follow_m", "0 (a fixed datum) or at least 100 m");
  } else if (f.ok() && 2.0 * c.datum_follow_m >= range) {
    f.fail("datum_follow_m",
           "must be below half of position_range_m (the first fix after a move "
           "must pass the range test)");
  }
  if (!f.ok()) {
    return Status::kInvalidArgument;
  }
  o.period_s = period;
  o.wave_frequency_rad_s = dp::Vector3::Constant(w0);
  o.wave_damping = dp::Vector3::Constant(lambda);
  o.cutoff_rad_s = dp::Vector3::Constant(cutoff);
  c.memory.period_s = period;
  c.position_count = np;
  c.heading_count = nh;
  for (std::size_t k = 0U; k < estimation::kMaxReferences; ++k) {
    estimation::ReferenceConfig& p = c.position[k];
    p.sigma = k < np ? psigma[k] : psigma[0];
    p.vote_gate = k < np ? pvote[k] : pvote[0];
    p.timeout_s = ptimeout;
    p.range = range;
    p.frozen_samples = static_cast<std::uint32_t>(pfrozen);
    p.jump_gate = pjump;
    p.variance_gain = gain;
    p.reacquire_s = reacquire;
    p.disagree_time_constant_s = pdisagree;
    estimation::ReferenceConfig& h = c.heading[k];
    h.sigma = k < nh ? hsigma[k] : hsigma[0];
    h.timeout_s = htimeout;
    h.range = 2.0 * std::numbers::pi;  // any angle within +-2 pi as received
    h.frozen_samples = static_cast<std::uint32_t>(hfrozen);
    h.jump_gate = hjump;
    h.vote_gate = hvote;
    h.variance_gain = gain;
    h.reacquire_s = reacquire;
    h.disagree_time_constant_s = hdisagree;
  }
  c.origin_lat_rad = lat * std::numbers::pi / 180.0;
  c.origin_lon_rad = lon * std::numbers::pi / 180.0;
  e = c;
  return Status::kOk;
}

// --- sensors.json -------------------------------------------------------------------------------
Status read_sensors(File& f, app::DecoderConfig& d, std::size_t positions, std::size_t headings) {
  const json& r = f.root();
  const app::SensorRegistry* reg = d.sensors;
  if (reg == nullptr || app::validate_sensor_registry(*reg) != Status::kOk) {
    f.fail_file("the firmware's sensor registry is invalid");
    return Status::kInvalidArgument;
  }
  for (const auto& item : r.items()) {
    bool known = item.key() == "name" || item.key() == "conventions";
    for (const app::SensorDevice& dev : reg->devices) {
      known = known || item.key() == dev.config_key ||
              (dev.names_key != nullptr && item.key() == dev.names_key);
    }
    if (!known) {
      f.fail(item.key(),
             "unknown field (a device of the sensor registry, its NAMEs, name, conventions)");
      return Status::kInvalidArgument;
    }
  }
  auto sources = d.sources;
  for (std::size_t k = 0U; k < reg->devices.size(); ++k) {
    const app::SensorDevice& dev = reg->devices[k];
    const json* v = f.get(r, "", dev.config_key, nullptr);
    if (v == nullptr) {
      return Status::kInvalidArgument;
    }
    sources[k].fill(app::kNoSource);
    const bool list = dev.units > 1U;
    if (list && (!v->is_array() || v->empty() || v->size() > dev.units)) {
      f.fail(dev.config_key,
             "expected an array of 1.." + std::to_string(dev.units) + " source addresses");
      return Status::kInvalidArgument;
    }
    const std::size_t n = list ? v->size() : 1U;
    const std::size_t want = k == app::kGnssDevice   ? positions
                             : k == app::kGyroDevice ? headings
                                                     : n;
    if (n != want) {
      f.fail(dev.config_key, std::to_string(n) + " addresses, but estimation.json has " +
                                 std::to_string(want) + " references of this kind");
      return Status::kInvalidArgument;
    }
    for (std::size_t u = 0U; u < n; ++u) {
      const json& a = list ? (*v)[u] : *v;
      const std::string field = list ? std::string(dev.config_key) + "[" + std::to_string(u) + "]"
                                     : std::string(dev.config_key);
      if (!a.is_number_integer() || a.get<long long>() < 0 || a.get<long long>() > 253) {
        f.fail(field, "expected an NMEA 2000 source address 0..253");
        return Status::kInvalidArgument;
      }
      sources[k][u] = static_cast<std::uint8_t>(a.get<long long>());
    }
  }
  // One address is one unit of a device (the decoder's rule: app::first_duplicate_source); a
  // GNSS compass may send position and heading from one address (different PGNs).
  for (std::size_t k = 0U; k < reg->devices.size(); ++k) {
    std::size_t first = 0U;
    std::size_t second = 0U;
    const std::uint8_t twice = app::first_duplicate_source(sources[k], first, second);
    if (twice != app::kNoSource) {
      f.fail(reg->devices[k].config_key, "source address " + std::to_string(twice) + " is units " +
                                             std::to_string(first) + " and " +
                                             std::to_string(second));
      return Status::kInvalidArgument;
    }
  }
  // NAMEs (optional per device): one per address, "0x" + 16 hex digits, as device lists print
  // the ISO NAME of PGN 60928. A unit bound by NAME follows its device's address claims.
  app::SensorNames names{};
  auto unit_field = [&](std::size_t k, std::size_t u) {
    const app::SensorDevice& dev = reg->devices[k];
    const char* key = dev.names_key != nullptr ? dev.names_key : dev.config_key;
    return dev.units > 1U ? std::string(key) + "[" + std::to_string(u) + "]" : std::string(key);
  };
  for (std::size_t k = 0U; k < reg->devices.size(); ++k) {
    const app::SensorDevice& dev = reg->devices[k];
    if (dev.names_key == nullptr || !r.contains(dev.names_key)) {
      continue;
    }
    const json* v = f.get(r, "", dev.names_key, nullptr);
    if (v == nullptr) {
      return Status::kInvalidArgument;
    }
    const bool list = dev.units > 1U;
    std::size_t n = 0U;
    for (std::size_t u = 0U; u < app::kMaxSensorUnits; ++u) {
      n += sources[k][u] != app::kNoSource ? 1U : 0U;
    }
    if (list && (!v->is_array() || v->size() != n)) {
      f.fail(dev.names_key, "expected an array of " + std::to_string(n) +
                                " NAMEs, one per address of " + dev.config_key);
      return Status::kInvalidArgument;
    }
    for (std::size_t u = 0U; u < n; ++u) {
      const json& a = list ? (*v)[u] : *v;
      protocol::IsoName name = 0U;
      if (!a.is_string() || !protocol::parse_iso_name(a.get<std::string>().c_str(), name)) {
        f.fail(unit_field(k, u), "expected an ISO NAME: \"0x\" and 16 hex digits (PGN 60928)");
        return Status::kInvalidArgument;
      }
      if (name == 0U) {
        f.fail(unit_field(k, u), "NAME 0x0000000000000000 is no device's");
        return Status::kInvalidArgument;
      }
      names[k][u] = name;
    }
  }
  const app::NameProblem np = app::check_sensor_names(sources, names);
  using Kind = app::NameProblem::Kind;
  if (np.kind != Kind::kNone) {
    const std::string a = unit_field(np.device_a, np.unit_a);
    const std::string b = unit_field(np.device_b, np.unit_b);
    const std::string why =
        np.kind == Kind::kNameTwiceInDevice ? "duplicate NAME: also " + b
        : np.kind == Kind::kOneNameTwoAddresses
            ? "the same NAME as " + b + " (one device) at another address"
        : np.kind == Kind::kTwoNamesOneAddress
            ? "another NAME than " + b + " at the same address (two devices, one address)"
            : "a NAME for a unit without an address";
    f.fail(a, why);
    return Status::kInvalidArgument;
  }
  d.sources = sources;
  d.names = names;
  return Status::kOk;
}

// --- feedforward.json ---------------------------------------------------------------------------
Status read_feedforward(File& f, estimation::EstimatorConfig& e) {
  const json& r = f.root();
  f.only(r, "",
         {"format", "name", "derived_from", "derivation", "conventions", "wind", "fluid_memory"});
  std::string format;
  if (f.text(r, "", "format", format) && format != "dp vessel feedforward 1") {
    f.fail("format", "'" + format + "', expected 'dp vessel feedforward 1'");
  }
  const json* w = f.get(r, "", "wind", nullptr);
  const json* m = f.get(r, "", "fluid_memory", nullptr);
  if (w == nullptr || m == nullptr || !f.ok()) {
    return Status::kInvalidArgument;
  }
  if (!w->is_object()) {
    f.fail("wind", "expected an object");
    return Status::kInvalidArgument;
  }
  f.only(*w, "wind",
         {"frontal_area_m2", "lateral_area_m2", "lateral_centroid_x_m", "length_overall_m",
          "air_density_kg_m3", "blendermann_CD_t", "blendermann_CD_l_AF_bow",
          "blendermann_CD_l_AF_stern", "blendermann_delta"});
  estimation::WindModelConfig wind;
  (void)f.number(*w, "wind", "frontal_area_m2", "m^2", 1e-3, 1e6, wind.frontal_area_m2);
  (void)f.number(*w, "wind", "lateral_area_m2", "m^2", 1e-3, 1e6, wind.lateral_area_m2);
  (void)f.number(*w, "wind", "lateral_centroid_x_m", "m", -500.0, 500.0, wind.lateral_centroid_x_m);
  (void)f.number(*w, "wind", "length_overall_m", "m", 1.0, 600.0, wind.length_overall_m);
  (void)f.number(*w, "wind", "air_density_kg_m3", "kg/m^3", 0.5, 2.0, wind.air_density_kg_m3);
  (void)f.number(*w, "wind", "blendermann_CD_t", "1", 0.0, 5.0, wind.cd_t);
  (void)f.number(*w, "wind", "blendermann_CD_l_AF_bow", "1", 0.0, 5.0, wind.cd_l_af_bow);
  (void)f.number(*w, "wind", "blendermann_CD_l_AF_stern", "1", 0.0, 5.0, wind.cd_l_af_stern);
  (void)f.number(*w, "wind", "blendermann_delta", "1", 0.0, 5.0, wind.delta);
  // The five horizontal pairs, in the estimator's order.
  constexpr std::array<std::array<int, 2>, estimation::kMemoryPairs> kPairs{
      {{1, 1}, {2, 2}, {2, 6}, {6, 2}, {6, 6}}};
  if (!m->is_array() || m->size() != estimation::kMemoryPairs) {
    f.fail("fluid_memory", "expected the 5 horizontal pairs (1,1), (2,2), (2,6), (6,2), (6,6)");
    return Status::kInvalidArgument;
  }
  estimation::FluidMemoryConfig mem = e.memory;
  mem.pair_count = estimation::kMemoryPairs;
  const auto dof_index = [](int dof) { return dof == 1 ? 0U : dof == 2 ? 1U : 2U; };
  for (std::size_t k = 0U; k < estimation::kMemoryPairs && f.ok(); ++k) {
    const json& pr = (*m)[k];
    const std::string p = "fluid_memory[" + std::to_string(k) + "]";
    if (!pr.is_object()) {
      f.fail(p, "expected an object");
      return Status::kInvalidArgument;
    }
    f.only(pr, p, {"i", "j", "Ar", "Br", "Cr", "Dr"});
    long long i = 0;
    long long j = 0;
    (void)f.integer(pr, p, "i", 1, 6, i);
    (void)f.integer(pr, p, "j", 1, 6, j);
    if (f.ok() && (i != kPairs[k][0] || j != kPairs[k][1])) {
      f.fail(p, "pair (" + std::to_string(i) + ", " + std::to_string(j) + "), expected (" +
                    std::to_string(kPairs[k][0]) + ", " + std::to_string(kPairs[k][1]) + ")");
    }
    const json* ar = f.get(pr, p, "Ar", nullptr);
    if (ar == nullptr || !f.ok()) {
      return Status::kInvalidArgument;
    }
    const std::size_t order = ar->is_array() ? ar->size() : 0U;
    if (order < 1U || order > estimation::kMemoryOrder) {
      f.fail(p + ".Ar",
             "expected a square matrix of order 1.." + std::to_string(estimation::kMemoryOrder));
      return Status::kInvalidArgument;
    }
    estimation::MemoryPair mp;
    mp.output_dof = dof_index(static_cast<int>(i));
    mp.input_dof = dof_index(static_cast<int>(j));
    mp.order = order;
    for (std::size_t a = 0U; a < order; ++a) {
      const json& row = (*ar)[a];
      if (!row.is_array() || row.size() != order) {
        f.fail(p + ".Ar[" + std::to_string(a) + "]",
               "expected a row of " + std::to_string(order) + " numbers");
        return Status::kInvalidArgument;
      }
      for (std::size_t b = 0U; b < order; ++b) {
        (void)f.number_value(row[b], p + ".Ar", -kBig, kBig,
                             mp.a(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)));
      }
    }
    std::array<double, estimation::kMemoryOrder> br{};
    std::array<double, estimation::kMemoryOrder> cr{};
    std::size_t got = 0U;
    (void)f.numbers(pr, p, "Br", nullptr, order, -kBig, kBig, br, got);
    (void)f.numbers(pr, p, "Cr", nullptr, order, -kBig, kBig, cr, got);
    (void)f.number(pr, p, "Dr", nullptr, -kBig, kBig, mp.d);
    for (std::size_t a = 0U; a < order; ++a) {
      mp.b(static_cast<Eigen::Index>(a)) = br[a];
      mp.c(static_cast<Eigen::Index>(a)) = cr[a];
    }
    mem.pairs[k] = mp;
  }
  if (!f.ok()) {
    return Status::kInvalidArgument;
  }
  e.wind = wind;
  e.memory = mem;
  return Status::kOk;
}

Status fail_with(PackageError& error, const char* dir, const char* what) noexcept {
  (void)std::snprintf(error.data(), error.size(), "vessel package '%s': %s", dir, what);
  return Status::kInvalidArgument;
}

}  // namespace

dp::Vector3 layout_force_bound(const allocation::AllocatorConfig& a) noexcept {
  dp::Vector3 bound = dp::Vector3::Zero();
  for (std::size_t k = 0U; k < a.thruster_count && k < a.thrusters.size(); ++k) {
    const allocation::ThrusterConfig& t = a.thrusters[k];
    const double f = std::fmax(std::fabs(t.min_thrust_N), std::fabs(t.max_thrust_N));
    if (t.type == allocation::ThrusterType::kAzimuth) {
      bound += dp::Vector3{f, f, f * std::hypot(t.x_m, t.y_m)};
    } else {
      const double c = std::cos(t.direction_rad);
      const double s = std::sin(t.direction_rad);
      bound +=
          dp::Vector3{f * std::fabs(c), f * std::fabs(s), f * std::fabs(t.x_m * s - t.y_m * c)};
    }
  }
  return bound;
}

Status load_vessel_package(const char* dir, app::DpNodeConfig& node, VesselIdentity& identity,
                           PackageError& error) noexcept {
  error.fill('\0');
  if (dir == nullptr || dir[0] == '\0') {
    return fail_with(error, "", "no package directory given");
  }
  app::DpNodeConfig n = node;
  VesselIdentity id;
  // Each file in turn; the first error stops the load (its message names file and field).
  using Reader = Status (*)(File&, app::DpNodeConfig&, VesselIdentity&);
  constexpr std::array<Reader, kPackageFiles.size()> kReaders{
      [](File& f, app::DpNodeConfig& /*c*/, VesselIdentity& i) { return read_package(f, i); },
      [](File& f, app::DpNodeConfig& c, VesselIdentity& /*i*/) { return read_control_model(f, c); },
      [](File& f, app::DpNodeConfig& c, VesselIdentity& /*i*/) { return read_controller(f, c); },
      [](File& f, app::DpNodeConfig& c, VesselIdentity& /*i*/) { return read_pid(f, c); },
      [](File& f, app::DpNodeConfig& c, VesselIdentity& i) {
        return read_thrusters(f, i, c.allocator);
      },
      [](File& f, app::DpNodeConfig& c, VesselIdentity& /*i*/) {
        return read_allocation(f, c.allocator);
      },
      [](File& f, app::DpNodeConfig& c, VesselIdentity& i) {
        return read_estimation(f, c.estimator, i);
      },
      [](File& f, app::DpNodeConfig& c, VesselIdentity& /*i*/) {
        return read_sensors(f, c.decoder, c.estimator.position_count, c.estimator.heading_count);
      },
      [](File& f, app::DpNodeConfig& c, VesselIdentity& /*i*/) {
        return read_feedforward(f, c.estimator);
      }};
  for (std::size_t k = 0U; k < kPackageFiles.size(); ++k) {
    File f(dir, kPackageFiles[k], error);
    const Status opened = f.open();
    if (opened != Status::kOk) {
      return opened;
    }
    if (kReaders[k](f, n, id) != Status::kOk || !f.ok()) {
      if (error[0] == '\0') {
        (void)fail_with(error, dir, kPackageFiles[k]);
      }
      return Status::kInvalidArgument;
    }
  }
  n.decoder.thruster_count = n.allocator.thruster_count;
  id.thruster_count = n.allocator.thruster_count;
  // A limit the layout can never produce is a package error, not a runtime saturation: each
  // axis' limit alone, in both signs, must be attainable in steady state by the allocator itself
  // (azimuths at their best angles, forbidden sectors kept) with every thruster available, to
  // the consequence analysis' tolerance (allocation.json consequence_relative_residual).
  const auto alloc = std::make_unique<allocation::ThrustAllocator>();
  if (alloc->init(n.allocator) != Status::kOk) {
    return fail_with(error, dir,
                     "thrusters.json / allocation.json: the allocator refuses the layout or its "
                     "settings (firmware/allocation/allocator.hpp, init)");
  }
  constexpr std::array<const char*, 3> kAxis{"surge_N", "sway_N", "yaw_Nm"};
  for (Eigen::Index i = 0; i < 3; ++i) {
    for (const double sign : {1.0, -1.0}) {
      dp::Vector3 tau = dp::Vector3::Zero();
      tau(i) = sign * n.limits.max_abs(i);
      const double residual = alloc->steady_state_residual(tau, dp::kMaxThrusters);
      if (!(residual <= n.allocator.consequence_relative_residual)) {
        std::array<char, 320> what{};
        (void)std::snprintf(
            what.data(), what.size(),
            "controller.json: field 'generalized_force_limits.%s': %g is more than the thruster "
            "layout can produce on that axis (thrusters.json: %s%g leaves a relative residual of "
            "%.3g; every unit at its best gives at most %g)",
            kAxis[static_cast<std::size_t>(i)], n.limits.max_abs(i), sign > 0.0 ? "+" : "-",
            n.limits.max_abs(i), residual, layout_force_bound(n.allocator)(i));
        return fail_with(error, dir, what.data());
      }
    }
  }
  app::apply_control_period(n);
  const char* field = nullptr;
  if (app::validate_node_config(n, &field) != Status::kOk) {
    std::array<char, 256> what{};
    (void)std::snprintf(what.data(), what.size(),
                        "the firmware refuses the resulting configuration (field '%s')",
                        field != nullptr ? field : "?");
    return fail_with(error, dir, what.data());
  }
  node = n;
  identity = id;
  return Status::kOk;
}

}  // namespace dp::vessel
