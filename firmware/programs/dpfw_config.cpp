#include "firmware/programs/dpfw_config.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

namespace dp::programs {

namespace {

using nlohmann::json;

// Where and why a text is not valid JSON, from nlohmann's SAX interface (no exceptions): the
// parser's message, e.g. "parse error at line 3, column 7: syntax error while parsing ...".
class JsonErrorLocator final : public nlohmann::json_sax<json> {
 public:
  bool null() override { return true; }
  bool boolean(bool /*val*/) override { return true; }
  bool number_integer(number_integer_t /*val*/) override { return true; }
  bool number_unsigned(number_unsigned_t /*val*/) override { return true; }
  bool number_float(number_float_t /*val*/, const string_t& /*s*/) override { return true; }
  bool string(string_t& /*val*/) override { return true; }
  bool binary(binary_t& /*val*/) override { return true; }
  bool start_object(std::size_t /*elements*/) override { return true; }
  bool key(string_t& /*val*/) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t /*elements*/) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t /*position*/, const std::string& /*last_token*/,
                   const nlohmann::detail::exception& ex) override {
    // what() = "[json.exception.parse_error.101] parse error at line L, column C: reason"
    const char* w = ex.what();
    const char* tail = std::strstr(w, "] ");
    message_ = tail != nullptr ? tail + 2 : w;
    return false;
  }
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  std::string message_;
};

struct Reader {
  const json* root{nullptr};
  ErrorText* error{nullptr};
  bool ok{true};

  void fail(const char* field, const char* what) noexcept {
    if (ok) {
      (void)std::snprintf(error->data(), error->size(), "config field '%s': %s", field, what);
    }
    ok = false;
  }

  /// The value of a field, unwrapping {"value": ...}; nullptr if absent.
  const json* get(const char* field) noexcept {
    const auto it = root->find(field);
    if (it == root->end()) {
      return nullptr;
    }
    if (it->is_object()) {
      const auto v = it->find("value");
      if (v == it->end()) {
        fail(field, "object without \"value\"");
        return nullptr;
      }
      return &*v;
    }
    return &*it;
  }

  void number(const char* field, double& out, double lo, double hi, const char* what) noexcept {
    const json* v = get(field);
    if (v == nullptr) {
      return;
    }
    if (!v->is_number()) {
      fail(field, "expected a number");
      return;
    }
    const double d = v->get<double>();
    if (!std::isfinite(d) || d < lo || d > hi) {
      fail(field, what);
      return;
    }
    out = d;
  }

  void positive(const char* field, double& out) noexcept {
    const json* v = get(field);
    if (v != nullptr && v->is_number() && !(v->get<double>() > 0.0)) {
      fail(field, "expected a number > 0");
      return;
    }
    number(field, out, 0.0, 1e300, "expected a finite number > 0");
  }

  void seconds(const char* field, TimeNs& out) noexcept {
    double s = static_cast<double>(out) * 1e-9;
    positive(field, s);
    if (s > 1e6) {
      fail(field, "expected at most 1e6 s");
      return;
    }
    out = static_cast<TimeNs>(std::llround(s * 1e9));
  }

  void boolean(const char* field, bool& out) noexcept {
    const json* v = get(field);
    if (v == nullptr) {
      return;
    }
    if (!v->is_boolean()) {
      fail(field, "expected true or false");
      return;
    }
    out = v->get<bool>();
  }

  void address(const json& v, const char* field, std::uint8_t& out) noexcept {
    if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 253) {
      fail(field, "expected an NMEA 2000 source address 0..253");
      return;
    }
    out = static_cast<std::uint8_t>(v.get<long long>());
  }

  void address(const char* field, std::uint8_t& out) noexcept {
    const json* v = get(field);
    if (v != nullptr) {
      address(*v, field, out);
    }
  }

  /// A device's source addresses: one address when the device has one unit, else a list of
  /// at most `units` addresses (the rest not fitted).
  void sources(const app::SensorDevice& device, app::SourceAddresses& out) noexcept {
    const char* field = device.config_key;
    const json* v = get(field);
    if (v == nullptr) {
      return;
    }
    if (device.units == 1U) {
      address(*v, field, out[0]);
      return;
    }
    if (!v->is_array() || v->size() > device.units) {
      std::array<char, 64> what{};
      (void)std::snprintf(what.data(), what.size(),
                          "expected an array of at most %zu source addresses", device.units);
      fail(field, what.data());
      return;
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i] = app::kNoSource;
      if (i < v->size()) {
        address((*v)[i], field, out[i]);
      }
    }
    std::size_t first = 0U;
    std::size_t second = 0U;
    const std::uint8_t twice = app::first_duplicate_source(out, first, second);
    if (twice != app::kNoSource) {
      std::array<char, 64> what{};
      (void)std::snprintf(what.data(), what.size(), "source address %u used twice",
                          static_cast<unsigned>(twice));
      fail(field, what.data());
    }
  }

  /// Three finite numbers; each > 0, or >= 0 when zero_allowed (0 meaning "off" / "default").
  void vector3(const char* field, dp::Vector3& out, bool zero_allowed = false) noexcept {
    const json* v = get(field);
    if (v == nullptr) {
      return;
    }
    if (!v->is_array() || v->size() != 3U) {
      fail(field, "expected an array of 3 numbers");
      return;
    }
    for (std::size_t i = 0; i < 3U; ++i) {
      const json& e = (*v)[i];
      const bool in_range = e.is_number() && std::isfinite(e.get<double>()) &&
                            (e.get<double>() > 0.0 || (zero_allowed && e.get<double>() == 0.0));
      if (!in_range) {
        fail(field,
             zero_allowed ? "expected 3 finite numbers >= 0" : "expected 3 finite numbers > 0");
        return;
      }
      out(static_cast<Eigen::Index>(i)) = e.get<double>();
    }
  }

  void interface(const char* field, std::array<char, 16>& out) noexcept {
    const json* v = get(field);
    if (v == nullptr) {
      return;
    }
    if (!v->is_string() ||
        set_interface(out, v->get_ref<const std::string&>().c_str()) != Status::kOk) {
      fail(field, "expected an interface name of 1..15 characters");
    }
  }
};

// Sensor source fields come from the sensor registry (app::SensorDevice::config_key).
constexpr std::array<const char*, 77> kKnownFields{"name",
                                                   "conventions",
                                                   "source",
                                                   "comment",
                                                   "sensor_interface",
                                                   "control_interface",
                                                   "period_ms",
                                                   "controller_kind",
                                                   "nmpc_T_s",
                                                   "nmpc_lambda1",
                                                   "nmpc_lambda2",
                                                   "nmpc_lambda3",
                                                   "nmpc_output_weight",
                                                   "nmpc_axis_horizon_s",
                                                   "demand_filter_time_constant_s",
                                                   "limit_surge_N",
                                                   "limit_sway_N",
                                                   "limit_yaw_Nm",
                                                   "e2e_timeout_ms",
                                                   "e2e_max_delta",
                                                   "e2e_sync_frames",
                                                   "setpoint_raw_step",
                                                   "setpoint_natural_frequency_rad_s",
                                                   "setpoint_damping",
                                                   "setpoint_max_speed_m_s",
                                                   "setpoint_max_yaw_rate_rad_s",
                                                   "setpoint_max_distance_m",
                                                   "timeout_operator_heartbeat_s",
                                                   "timeout_thruster_feedback_s",
                                                   "timeout_rate_of_turn_s",
                                                   "timeout_attitude_s",
                                                   "timeout_wind_s",
                                                   "no_thruster_grace_s",
                                                   "setpoint_alarm_hold_s",
                                                   "resume_window_s",
                                                   "resume_timeout_s",
                                                   "redundancy_instance",
                                                   "redundancy_peer_timeout_s",
                                                   "redundancy_listen_s",
                                                   "redundancy_state_on_sensor_bus",
                                                   "alarm_delay_saturation_s",
                                                   "alarm_delay_reference_rejected_s",
                                                   "alarm_hold_reference_rejected_s",
                                                   "alarm_hold_frame_auth_rejected_s",
                                                   "alarm_hold_sensor_address_conflict_s",
                                                   "babbler_max_frames_per_s",
                                                   "gnss_fix_max_lag_s",
                                                   "alarm_hold_bus_babbler_s",
                                                   "frame_loss_max_ratio",
                                                   "frame_loss_window_s",
                                                   "frame_loss_min_frames",
                                                   "alarm_hold_frame_loss_s",
                                                   "alarm_cause_hold_s",
                                                   "alarm_hold_bus_down_s",
                                                   "alarm_delay_bus_error_passive_s",
                                                   "auth_freshness_window_s",
                                                   "auth_pair_timeout_s",
                                                   "auth_fresh_pair_s",
                                                   "saturation_shortfall_ratio",
                                                   "alarm_delay_consequence_s",
                                                   "alarm_delay_standby_degraded_s",
                                                   "alarm_overrun_count",
                                                   "alarm_overrun_window_s",
                                                   "wind_check_max_step_m_s",
                                                   "wind_check_max_rejected_in_row",
                                                   "wind_check_freeze_samples",
                                                   "wind_check_fault_hold_s",
                                                   "attitude_check_max_rate_rad_s",
                                                   "attitude_check_margin_rad",
                                                   "attitude_check_max_rejected_in_row",
                                                   "attitude_check_fault_hold_s",
                                                   "thruster_monitor_thrust_tolerance_ratio",
                                                   "thruster_monitor_time_constant_spread",
                                                   "thruster_monitor_azimuth_tolerance_rad",
                                                   "thruster_monitor_hold_s",
                                                   "thruster_monitor_freeze_s",
                                                   "thruster_monitor_freeze_span_ratio"};

bool known(const std::string& key, const app::SensorRegistry& sensors) noexcept {
  for (const char* k : kKnownFields) {
    if (key == k) {
      return true;
    }
  }
  for (const app::SensorDevice& d : sensors.devices) {
    if (key == d.config_key) {
      return true;
    }
  }
  return false;
}

}  // namespace

Status set_interface(std::array<char, 16>& dst, const char* name) noexcept {
  if (name == nullptr) {
    return Status::kInvalidArgument;
  }
  const std::size_t n = std::strlen(name);
  if (n == 0U || n >= dst.size()) {
    return Status::kInvalidArgument;
  }
  dst.fill('\0');
  std::memcpy(dst.data(), name, n);
  return Status::kOk;
}

Status default_dpfw_config(DpfwConfig& out) noexcept {
  DpfwConfig c;
  if (app::default_node_settings(c.node) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  out = c;
  return Status::kOk;
}

Status set_period(DpfwConfig& cfg, TimeNs period_ns, ErrorText& error) noexcept {
  if (period_ns <= 0 || period_ns > 10 * kNsPerS) {
    (void)std::snprintf(error.data(), error.size(), "period: expected 0 < period <= 10 s");
    return Status::kInvalidArgument;
  }
  const double s = static_cast<double>(period_ns) * 1e-9;
  cfg.node.period_ns = period_ns;
  app::apply_control_period(cfg.node);  // what DpNode::init will do: the copy shows it
  const char* field = nullptr;
  if (app::validate_node_config(cfg.node, &field) != Status::kOk) {
    (void)std::snprintf(error.data(), error.size(), "config field '%s' invalid with period %g s",
                        field != nullptr ? field : "?", s);
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

Status parse_dpfw_config(const char* text, std::size_t length, DpfwConfig& out,
                         ErrorText& error) noexcept {
  error.fill('\0');
  const json root = json::parse(text, text + length, nullptr, false);
  if (root.is_discarded()) {
    JsonErrorLocator where;
    (void)json::sax_parse(text, text + length, &where);
    (void)std::snprintf(error.data(), error.size(), "config: not valid JSON: %s",
                        where.message().empty() ? "?" : where.message().c_str());
    return Status::kInvalidArgument;
  }
  if (!root.is_object()) {
    (void)std::snprintf(error.data(), error.size(), "config: top level must be an object");
    return Status::kInvalidArgument;
  }
  Reader r{&root, &error};
  const app::SensorRegistry* sensors = out.node.decoder.sensors;
  if (sensors == nullptr || app::validate_sensor_registry(*sensors) != Status::kOk) {
    (void)std::snprintf(error.data(), error.size(), "config: invalid sensor registry");
    return Status::kInvalidArgument;
  }
  for (const auto& item : root.items()) {
    if (!known(item.key(), *sensors)) {
      r.fail(item.key().c_str(), "unknown field");
      return Status::kInvalidArgument;
    }
  }
  DpfwConfig c = out;
  app::DpNodeConfig& n = c.node;
  r.interface("sensor_interface", c.sensor_interface);
  r.interface("control_interface", c.control_interface);
  double period_ms = static_cast<double>(n.period_ns) / 1e6;
  r.number("period_ms", period_ms, 1.0, 10000.0, "expected 1..10000 ms");
  if (const json* k = r.get("controller_kind"); k != nullptr) {
    const std::string kind = k->is_string() ? k->get<std::string>() : std::string{};
    if (!app::parse_controller_kind(kind, n.controller_kind)) {
      // The names come from the controller table: "a", "b" or "c".
      std::string what = "expected ";
      for (std::size_t i = 0U; i < app::kControllerCount; ++i) {
        if (i > 0U) {
          what += i + 1U == app::kControllerCount ? " or " : ", ";
        }
        what += '"';
        what += app::kControllerTable[i].name;
        what += '"';
      }
      what += " (the law; its tuning: the nmpc_* fields)";
      r.fail("controller_kind", what.c_str());
    }
  }
  r.positive("nmpc_T_s", n.nmpc.horizon_s);
  r.number("nmpc_lambda1", n.nmpc.lambda1, 0.0, 1e300, "expected a number >= 0");
  r.positive("nmpc_lambda2", n.nmpc.lambda2);
  r.number("nmpc_lambda3", n.nmpc.lambda3, 0.0, 1e300, "expected a number >= 0");
  r.vector3("nmpc_output_weight", n.nmpc.output_weight);
  r.vector3("nmpc_axis_horizon_s", n.nmpc.axis_horizon_s, true);
  r.vector3("demand_filter_time_constant_s", n.demand_filter_time_constant_s, true);
  r.positive("limit_surge_N", n.limits.max_abs.x());
  r.positive("limit_sway_N", n.limits.max_abs.y());
  r.positive("limit_yaw_Nm", n.limits.max_abs.z());
  for (std::size_t d = 0U; d < sensors->devices.size(); ++d) {
    if (r.get(sensors->devices[d].config_key) != nullptr) {
      // The site file binds this device's units by address: the package's NAMEs for it go.
      n.decoder.names[d].fill(0U);
    }
    r.sources(sensors->devices[d], n.decoder.sources[d]);
  }
  if (app::check_sensor_names(n.decoder.sources, n.decoder.names).kind !=
      app::NameProblem::Kind::kNone) {
    r.fail("sensor sources", "an address of the site file is a NAME-bound unit's of the package");
  }
  double e2e_ms = static_cast<double>(n.decoder.e2e_timeout_ns) / 1e6;
  r.number("e2e_timeout_ms", e2e_ms, 1.0, 60000.0, "expected 1..60000 ms");
  double max_delta = n.decoder.e2e_max_delta;
  r.number("e2e_max_delta", max_delta, 1.0, 14.0, "expected 1..14");
  double sync = n.decoder.e2e_sync_frames;
  r.number("e2e_sync_frames", sync, 1.0, 15.0, "expected 1..15");
  r.boolean("setpoint_raw_step", n.setpoint.raw_step);
  r.positive("setpoint_natural_frequency_rad_s", n.setpoint.natural_frequency_rad_s);
  r.positive("setpoint_damping", n.setpoint.damping);
  r.positive("setpoint_max_speed_m_s", n.setpoint.max_speed_m_s);
  r.positive("setpoint_max_yaw_rate_rad_s", n.setpoint.max_yaw_rate_rad_s);
  r.positive("setpoint_max_distance_m", n.setpoint.max_distance_m);
  r.seconds("timeout_operator_heartbeat_s", n.timeouts.operator_heartbeat_ns);
  r.seconds("timeout_thruster_feedback_s", n.timeouts.thruster_feedback_ns);
  r.seconds("timeout_rate_of_turn_s", n.timeouts.rate_of_turn_ns);
  r.seconds("timeout_attitude_s", n.timeouts.attitude_ns);
  r.seconds("timeout_wind_s", n.timeouts.wind_ns);
  r.seconds("no_thruster_grace_s", n.timeouts.no_thruster_grace_ns);
  r.seconds("setpoint_alarm_hold_s", n.timeouts.setpoint_alarm_hold_ns);
  double resume_window_s = static_cast<double>(n.timeouts.resume_window_ns) * 1e-9;
  r.number("resume_window_s", resume_window_s, 0.0, 1e6, "expected 0..1e6 s (0: never resume)");
  n.timeouts.resume_window_ns = static_cast<TimeNs>(std::llround(resume_window_s * 1e9));
  r.seconds("resume_timeout_s", n.timeouts.resume_timeout_ns);
  if (const json* v = r.get("redundancy_instance"); v != nullptr) {
    const std::string inst = v->is_string() ? v->get<std::string>() : std::string{};
    if (inst == "A" || inst == "B") {
      n.redundancy.enabled = true;
      n.redundancy.instance = inst == "A" ? 0U : 1U;
    } else if (inst == "none") {
      n.redundancy.enabled = false;
    } else {
      r.fail("redundancy_instance", "expected \"A\", \"B\" (a redundant pair) or \"none\"");
    }
  }
  r.seconds("redundancy_peer_timeout_s", n.redundancy.peer_timeout_ns);
  r.seconds("redundancy_listen_s", n.redundancy.listen_ns);
  r.boolean("redundancy_state_on_sensor_bus", n.redundancy.state_on_sensor_bus);
  r.seconds("alarm_delay_saturation_s", n.alarm_settings.saturation_ns);
  r.seconds("alarm_delay_reference_rejected_s", n.alarm_settings.reference_rejected_ns);
  r.seconds("alarm_hold_reference_rejected_s", n.alarm_settings.reference_rejected_hold_ns);
  r.seconds("alarm_hold_frame_auth_rejected_s", n.alarm_settings.frame_auth_rejected_hold_ns);
  r.seconds("alarm_hold_sensor_address_conflict_s", n.alarm_settings.address_conflict_hold_ns);
  r.number("babbler_max_frames_per_s", n.babbler.max_frames_per_s, 1.0, 100000.0,
           "expected 1..100000 frames/s");
  r.seconds("alarm_hold_bus_babbler_s", n.babbler.hold_ns);
  r.number("frame_loss_max_ratio", n.frame_loss.max_loss_ratio, 1e-4, 0.5,
           "expected 0.0001..0.5 (a share of the frames)");
  r.seconds("frame_loss_window_s", n.frame_loss.window_ns);
  double min_frames = n.frame_loss.min_frames;
  r.number("frame_loss_min_frames", min_frames, 1.0, 100000.0, "expected 1..100000 frames");
  n.frame_loss.min_frames = static_cast<std::uint32_t>(min_frames);
  r.seconds("alarm_hold_frame_loss_s", n.frame_loss.hold_ns);
  double lag_s = static_cast<double>(n.gnss_fix_max_lag_ns) * 1e-9;
  r.number("gnss_fix_max_lag_s", lag_s, 0.0, 60.0, "expected 0..60 s (0: no check)");
  n.gnss_fix_max_lag_ns = static_cast<TimeNs>(std::llround(lag_s * 1e9));
  r.seconds("alarm_cause_hold_s", n.alarm_settings.cause_hold_ns);
  r.seconds("alarm_hold_bus_down_s", n.alarm_settings.bus_down_hold_ns);
  r.seconds("alarm_delay_bus_error_passive_s", n.alarm_settings.bus_error_passive_ns);
  double window_s = static_cast<double>(n.security.verifier.window_ms) * 1e-3;
  r.number("auth_freshness_window_s", window_s, 0.001, 3600.0, "expected 0.001..3600 s");
  n.security.verifier.window_ms = static_cast<std::int64_t>(std::llround(window_s * 1e3));
  r.seconds("auth_pair_timeout_s", n.security.verifier.pair_timeout_ns);
  r.seconds("auth_fresh_pair_s", n.security.verifier.fresh_pair_ns);
  r.seconds("alarm_delay_consequence_s", n.alarm_settings.consequence_ns);
  r.seconds("alarm_delay_standby_degraded_s", n.alarm_settings.standby_degraded_ns);
  double overrun_count = n.alarm_settings.overrun_count;
  r.number("alarm_overrun_count", overrun_count, 1.0, static_cast<double>(app::kMaxOverrunCount),
           "expected 1..16 overruns");
  n.alarm_settings.overrun_count = static_cast<std::uint32_t>(overrun_count);
  r.seconds("alarm_overrun_window_s", n.alarm_settings.overrun_window_ns);
  r.number("saturation_shortfall_ratio", n.alarm_settings.saturation_shortfall_ratio, 1e-6, 1.0,
           "expected a ratio in (0, 1]");
  r.positive("wind_check_max_step_m_s", n.wind_check.max_step_m_s);
  double rejected_in_row = n.wind_check.max_rejected_in_row;
  r.number("wind_check_max_rejected_in_row", rejected_in_row, 1.0, 1000.0, "expected 1..1000");
  double freeze = n.wind_check.freeze_samples;
  r.number("wind_check_freeze_samples", freeze, 2.0, 10000.0, "expected 2..10000");
  r.seconds("wind_check_fault_hold_s", n.wind_check.fault_hold_ns);
  r.positive("attitude_check_max_rate_rad_s", n.attitude_check.max_rate_rad_s);
  r.number("attitude_check_margin_rad", n.attitude_check.margin_rad, 0.0, 1.0, "expected 0..1 rad");
  double att_rejected = n.attitude_check.max_rejected_in_row;
  r.number("attitude_check_max_rejected_in_row", att_rejected, 1.0, 1000.0, "expected 1..1000");
  r.seconds("attitude_check_fault_hold_s", n.attitude_check.fault_hold_ns);
  app::ThrusterMonitorConfig& tm = n.thruster_monitor;
  r.number("thruster_monitor_thrust_tolerance_ratio", tm.thrust_tolerance_ratio, 1e-6, 2.0,
           "expected a ratio of the rated thrust in (0, 2]");
  r.number("thruster_monitor_time_constant_spread", tm.time_constant_spread, 1.0, 10.0,
           "expected 1..10 (the drive's lag is T/spread .. T x spread)");
  r.number("thruster_monitor_azimuth_tolerance_rad", tm.azimuth_tolerance_rad, 1e-6,
           std::numbers::pi, "expected (0, pi] rad");
  r.seconds("thruster_monitor_hold_s", tm.hold_ns);
  r.seconds("thruster_monitor_freeze_s", tm.freeze_ns);
  r.number("thruster_monitor_freeze_span_ratio", tm.freeze_span_ratio, 1e-6, 2.0,
           "expected a ratio of the rated thrust in (0, 2]");
  if (!r.ok) {
    return Status::kInvalidArgument;
  }
  n.decoder.e2e_timeout_ns = static_cast<TimeNs>(std::llround(e2e_ms * 1e6));
  n.decoder.e2e_max_delta = static_cast<std::uint8_t>(max_delta);
  n.decoder.e2e_sync_frames = static_cast<std::uint8_t>(sync);
  n.wind_check.max_rejected_in_row = static_cast<std::uint32_t>(rejected_in_row);
  n.wind_check.freeze_samples = static_cast<std::uint32_t>(freeze);
  n.attitude_check.max_rejected_in_row = static_cast<std::uint32_t>(att_rejected);
  if (set_period(c, static_cast<TimeNs>(std::llround(period_ms * 1e6)), error) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  // Whatever else the decoder refuses (the reader has named the common cases).
  app::FrameDecoder probe;
  if (probe.init(n.decoder) != Status::kOk) {
    (void)std::snprintf(error.data(), error.size(),
                        "config: the frame decoder refuses the sensor sources");
    return Status::kInvalidArgument;
  }
  out = c;
  return Status::kOk;
}

Status load_dpfw_config_file(const char* path, DpfwConfig& out, ErrorText& error) noexcept {
  error.fill('\0');
  std::FILE* f = std::fopen(path, "rb");
  if (f == nullptr) {
    (void)std::snprintf(error.data(), error.size(), "config: cannot open '%s'", path);
    return Status::kIoError;
  }
  std::string text;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0U) {
    text.append(buf.data(), n);
    if (text.size() > (1U << 20U)) {
      (void)std::fclose(f);
      (void)std::snprintf(error.data(), error.size(), "config: '%s' larger than 1 MiB", path);
      return Status::kInvalidArgument;
    }
  }
  (void)std::fclose(f);
  return parse_dpfw_config(text.data(), text.size(), out, error);
}

}  // namespace dp::programs
