#include "sim_host/plant/sensors/sensor_config.hpp"

namespace dp::plant {
namespace {

using io::child_path;
using io::index_path;

double rate(const io::Json& j, const std::string& p) {
  return io::require_positive(io::number(j, "rate_hz", p), child_path(p, "rate_hz"));
}

double noise(const io::Json& j, const std::string& key, const std::string& p) {
  return io::require_non_negative(io::number(j, key, p), child_path(p, key));
}

const io::Json& array(const io::Json& doc, const std::string& key, std::size_t max) {
  const io::Json& a = io::require(doc, key, "");
  if (!a.is_array()) {
    throw FieldError(key, "expected an array");
  }
  if (a.size() > max) {
    throw FieldError(key, "at most " + std::to_string(max) + " entries");
  }
  return a;
}

SensorSuiteConfig parse(const io::Json& doc) {
  const std::string format = io::string(doc, "format", "");
  if (format != "dp-plant sensors 1") {
    throw FieldError("format", "expected \"dp-plant sensors 1\", got \"" + format + "\"");
  }
  SensorSuiteConfig c;
  const io::Json& datum = io::require(doc, "datum", "");
  c.datum.latitude_deg = io::number(datum, "latitude_deg", "datum");
  c.datum.longitude_deg = io::number(datum, "longitude_deg", "datum");
  if (c.datum.latitude_deg < -89.0 || c.datum.latitude_deg > 89.0) {
    throw FieldError("datum.latitude_deg", "must be within +-89 deg for the flat-earth model");
  }
  const io::Json& gnss = array(doc, "gnss", 3);
  for (std::size_t k = 0; k < gnss.size(); ++k) {
    const std::string p = index_path("gnss", k);
    GnssConfig g;
    g.id = io::string(gnss[k], "id", p);
    g.rate_hz = rate(gnss[k], p);
    g.lever_arm_m = io::as_vector3(io::require(gnss[k], "lever_arm_m", p), p + ".lever_arm_m");
    g.noise_std_m = noise(gnss[k], "noise_std_m", p);
    const Vector3 b = io::as_vector3(io::require(gnss[k], "bias_ne_m", p), p + ".bias_ne_m");
    g.bias_north_m = b[0];
    g.bias_east_m = b[1];
    c.gnss.push_back(g);
  }
  const io::Json& gyro = array(doc, "gyro", 3);
  for (std::size_t k = 0; k < gyro.size(); ++k) {
    const std::string p = index_path("gyro", k);
    GyroConfig g;
    g.id = io::string(gyro[k], "id", p);
    g.rate_hz = rate(gyro[k], p);
    g.noise_std_rad = noise(gyro[k], "noise_std_deg", p) * kRadPerDeg;
    g.bias_rad = io::number(gyro[k], "bias_deg", p) * kRadPerDeg;
    c.gyro.push_back(g);
  }
  if (io::has(doc, "rate_of_turn")) {
    const io::Json& r = doc["rate_of_turn"];
    c.rate_of_turn.present = true;
    c.rate_of_turn.rate_hz = rate(r, "rate_of_turn");
    c.rate_of_turn.noise_std_rad_s = noise(r, "noise_std_deg_s", "rate_of_turn") * kRadPerDeg;
    c.rate_of_turn.bias_rad_s = io::number(r, "bias_deg_s", "rate_of_turn") * kRadPerDeg;
  }
  const io::Json& mru = array(doc, "mru", 3);
  for (std::size_t k = 0; k < mru.size(); ++k) {
    const std::string p = index_path("mru", k);
    MruConfig m;
    m.id = io::string(mru[k], "id", p);
    m.rate_hz = rate(mru[k], p);
    m.noise_std_rad = noise(mru[k], "noise_std_deg", p) * kRadPerDeg;
    m.roll_bias_rad = io::number(mru[k], "roll_bias_deg", p) * kRadPerDeg;
    m.pitch_bias_rad = io::number(mru[k], "pitch_bias_deg", p) * kRadPerDeg;
    c.mru.push_back(m);
  }
  if (io::has(doc, "anemometer")) {
    const io::Json& a = doc["anemometer"];
    const std::string p = "anemometer";
    c.anemometer.present = true;
    c.anemometer.rate_hz = rate(a, p);
    c.anemometer.position_m = io::as_vector3(io::require(a, "position_m", p), p + ".position_m");
    c.anemometer.speed_noise_std_m_s = noise(a, "speed_noise_std_m_s", p);
    c.anemometer.angle_noise_std_rad = noise(a, "angle_noise_std_deg", p) * kRadPerDeg;
  }
  return c;
}

}  // namespace

LoadResult<SensorSuiteConfig> parse_sensor_config(const io::Json& doc, const std::string& file) {
  try {
    return parse(doc);
  } catch (const FieldError& e) {
    return LoadError{file, e.field(), e.reason()};
  }
}

LoadResult<SensorSuiteConfig> load_sensor_config(const std::string& path) {
  try {
    return parse_sensor_config(io::parse_json_file(path), path);
  } catch (const FieldError& e) {
    return LoadError{path, e.field(), e.reason()};
  }
}

}  // namespace dp::plant
