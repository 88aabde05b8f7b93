#include "sim_host/faults/fault_timeline.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <functional>
#include <set>
#include <sstream>

#include "firmware/protocol/gnss_position_data.hpp"
#include "sim_host/plant/io/toml_fields.hpp"

namespace dp::faults {
namespace {

using plant::FieldError;

constexpr const char* kFormat = "dp-fault-timeline-1";

struct KindName {
  FaultKind kind;
  const char* name;
};
constexpr std::array<KindName, 22> kKinds{{
    {FaultKind::kFreeze, "freeze"},
    {FaultKind::kDropout, "dropout"},
    {FaultKind::kOffset, "offset"},
    {FaultKind::kDrift, "drift"},
    {FaultKind::kNoise, "noise"},
    {FaultKind::kSpike, "spike"},
    {FaultKind::kFixDegraded, "fix_degraded"},
    {FaultKind::kLatency, "latency"},
    {FaultKind::kAddressChange, "address_change"},
    {FaultKind::kAddressTaken, "address_taken"},
    {FaultKind::kTrip, "trip"},
    {FaultKind::kStuck, "stuck"},
    {FaultKind::kDriveOff, "drive_off"},
    {FaultKind::kAzimuthStuck, "azimuth_stuck"},
    {FaultKind::kFeedbackLost, "feedback_lost"},
    {FaultKind::kFeedbackFrozen, "feedback_frozen"},
    {FaultKind::kFrameLoss, "frame_loss"},
    {FaultKind::kFrameDelay, "frame_delay"},
    {FaultKind::kFrameCorrupt, "frame_corrupt"},
    {FaultKind::kInterfaceDown, "interface_down"},
    {FaultKind::kBabbler, "babbler"},
    {FaultKind::kBusOff, "bus_off"},
}};

struct UnitName {
  UnitKind kind;
  const char* prefix;
  std::size_t max_index;  // sensors per kind the plant may have (1 for rot and wind)
};
constexpr std::array<UnitName, 5> kSensorUnits{{
    {UnitKind::kGnss, "gnss", 3U},
    {UnitKind::kGyro, "gyro", 3U},
    {UnitKind::kRateOfTurn, "rot", 1U},
    {UnitKind::kMru, "mru", 3U},
    {UnitKind::kWind, "wind", 1U},
}};

using plant::io::number_at;

Unit parse_unit(const std::string& s, const std::string& field) {
  Unit u{};
  if (s == "sensor_bus" || s == "control_bus") {
    u.kind = s == "sensor_bus" ? UnitKind::kSensorBus : UnitKind::kControlBus;
    return u;
  }
  if (s.rfind("thruster:", 0) == 0) {
    u.kind = UnitKind::kThruster;
    u.thruster_id = s.substr(9);
    if (u.thruster_id.empty()) {
      throw FieldError(field, "thruster:<id> without an id");
    }
    return u;
  }
  for (const UnitName& n : kSensorUnits) {
    const std::string prefix = n.prefix;
    if (s.rfind(prefix, 0) != 0) {
      continue;
    }
    const std::string rest = s.substr(prefix.size());
    u.kind = n.kind;
    if (n.max_index == 1U && rest.empty()) {
      u.index = 0;
      return u;
    }
    if (rest == "_all" && n.max_index > 1U) {
      u.index = Unit::kAll;
      return u;
    }
    if (rest.size() == 1U && rest[0] >= '1' && rest[0] <= '0' + static_cast<int>(n.max_index)) {
      u.index = static_cast<std::size_t>(rest[0] - '1');
      return u;
    }
  }
  throw FieldError(field, "unknown unit \"" + s +
                              "\" (gnss1..3, gnss_all, gyro1..3, gyro_all, rot, mru1..3, "
                              "mru_all, wind, thruster:<plant thruster id>, sensor_bus, "
                              "control_bus)");
}

FaultKind parse_kind(const std::string& s, const std::string& field) {
  for (const KindName& k : kKinds) {
    if (s == k.name) {
      return k.kind;
    }
  }
  throw FieldError(field, "unknown kind \"" + s +
                              "\" (sensors: freeze, dropout, offset, drift, noise, spike; "
                              "thrusters: trip, stuck, drive_off, azimuth_stuck, feedback_lost, "
                              "feedback_frozen; buses: frame_loss, frame_delay, frame_corrupt, "
                              "interface_down, babbler, bus_off)");
}

// A bus fault's parameters (the keys parse_fault allowed). Throws naming the field.
void parse_bus_params(const toml::table& t, Fault& f,
                      const std::function<std::string(const std::string&)>& field) {
  auto required = [&](const std::string& key) {
    const toml::node* n = t.get(key);
    if (n == nullptr) {
      throw FieldError(field(key), "missing field");
    }
    return number_at(*n, field(key));
  };
  BusFaultParams& b = f.bus;
  switch (f.kind) {
    case FaultKind::kFrameLoss:
    case FaultKind::kFrameCorrupt:
      b.percent = required("percent");
      if (!(b.percent > 0.0 && b.percent <= 100.0)) {
        throw FieldError(field("percent"), "must be within (0, 100] per cent of the frames");
      }
      break;
    case FaultKind::kFrameDelay:
      b.delay_ms = required("delay_ms");
      if (!(b.delay_ms > 0.0 && b.delay_ms <= 10000.0)) {
        throw FieldError(field("delay_ms"), "must be within (0, 10000] ms");
      }
      if (t.get("jitter_ms") != nullptr) {
        b.jitter_ms = required("jitter_ms");
        if (!(b.jitter_ms >= 0.0 && b.jitter_ms <= b.delay_ms)) {
          throw FieldError(field("jitter_ms"), "must be within [0, delay_ms]");
        }
      }
      break;
    case FaultKind::kBabbler: {
      const toml::node* n = t.get("id");
      if (n == nullptr) {
        throw FieldError(field("id"), "missing field");
      }
      // "0x000" (11 bits) or "0x18EEFF00" (29 bits, 8 digits): the digits say which, as in
      // can-utils' notation.
      const std::string text = plant::io::text_at(*n, field("id"));
      const bool hex = text.size() > 2U && text[0] == '0' && (text[1] == 'x' || text[1] == 'X');
      const std::string digits = hex ? text.substr(2) : "";
      if (!hex || (digits.size() != 3U && digits.size() != 8U) ||
          digits.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
        throw FieldError(field("id"),
                         "\"" + text + "\": expected 0x and 3 hex digits (11-bit) or 8 (29-bit)");
      }
      b.id = static_cast<std::uint32_t>(std::stoul(digits, nullptr, 16));
      b.extended = digits.size() == 8U;
      if ((!b.extended && b.id > 0x7FFU) || (b.extended && b.id > 0x1FFFFFFFU)) {
        throw FieldError(field("id"), "beyond the identifier's " +
                                          std::string(b.extended ? "29" : "11") + " bits");
      }
      b.rate_hz = required("rate_hz");
      if (!(b.rate_hz >= 1.0 && b.rate_hz <= 10000.0)) {
        throw FieldError(field("rate_hz"), "must be within [1, 10000] frames per second");
      }
      break;
    }
    case FaultKind::kBusOff:
      if (!std::isfinite(f.duration_s)) {
        throw FieldError(field("duration_s"),
                         "missing field (a bus-off ends with its driver's restart)");
      }
      b.passive_s = required("passive_s");
      if (!(b.passive_s >= 0.0 && b.passive_s <= f.duration_s)) {
        throw FieldError(field("passive_s"), "must be within [0, duration_s] s");
      }
      if (const toml::node* n = t.get("instance"); n != nullptr) {
        const std::string inst = plant::io::text_at(*n, field("instance"));
        if (inst != "A" && inst != "B") {
          throw FieldError(field("instance"), "\"" + inst + "\": expected \"A\" or \"B\"");
        }
        b.instance = inst == "A" ? 0U : 1U;
      }
      break;
    default:
      break;
  }
}

Fault parse_fault(const toml::table& t, std::size_t i) {
  const std::string name = "fault[" + std::to_string(i) + "]";
  auto field = [&](const std::string& key) { return name + "." + key; };
  auto text = [&](const std::string& key) {
    const toml::node* n = t.get(key);
    if (n == nullptr) {
      throw FieldError(field(key), "missing field");
    }
    return plant::io::text_at(*n, field(key));
  };
  Fault f{};
  f.unit = parse_unit(text("unit"), field("unit"));
  f.kind = parse_kind(text("kind"), field("kind"));
  const bool thruster = f.unit.kind == UnitKind::kThruster;
  const bool bus = is_bus(f.unit.kind);
  if (thruster != is_thruster_fault(f.kind) || bus != is_bus_fault(f.kind)) {
    throw FieldError(field("kind"), std::string("\"") + to_string(f.kind) +
                                        "\" does not apply to " +
                                        (thruster ? "a thruster"
                                         : bus    ? "a bus"
                                                  : "a sensor"));
  }

  // The keys this fault may have: common ones plus its kind's parameters.
  std::set<std::string> allowed{"unit", "kind", "start_s", "duration_s"};
  const std::size_t channels = channel_count(f.unit.kind);
  const bool per_channel =
      f.kind == FaultKind::kOffset || f.kind == FaultKind::kSpike || f.kind == FaultKind::kDrift;
  const std::string suffix = f.kind == FaultKind::kDrift ? "_per_s" : "";
  if (per_channel) {
    for (std::size_t c = 0; c < channels; ++c) {
      allowed.insert(std::string(channel_name(f.unit.kind, c)) + suffix);
    }
  }
  if (f.kind == FaultKind::kNoise) {
    allowed.insert("factor");
  }
  if (f.kind == FaultKind::kStuck) {
    allowed.insert("ratio");
  }
  if (f.kind == FaultKind::kFixDegraded) {
    if (f.unit.kind != UnitKind::kGnss) {
      throw FieldError(field("kind"), "\"fix_degraded\" applies to a GNSS receiver (gnss1..3)");
    }
    allowed.insert({"method", "hdop"});
  }
  if (f.kind == FaultKind::kLatency) {
    if (f.unit.kind != UnitKind::kGnss || f.unit.index == Unit::kAll) {
      throw FieldError(field("kind"), "\"latency\" applies to one GNSS receiver (gnss1..3)");
    }
    allowed.insert("delay_s");
  }
  const bool address_fault =
      f.kind == FaultKind::kAddressChange || f.kind == FaultKind::kAddressTaken;
  if (address_fault) {
    if (f.unit.kind == UnitKind::kRateOfTurn || is_bus(f.unit.kind) ||
        f.unit.kind == UnitKind::kThruster || f.unit.index == Unit::kAll) {
      throw FieldError(field("kind"), std::string("\"") + to_string(f.kind) +
                                          "\" applies to one sensor device (gnss1..3, gyro1..3, "
                                          "mru1..3, wind; rot moves with gyro1)");
    }
    allowed.insert("address");
  }
  if (f.kind == FaultKind::kFrameLoss || f.kind == FaultKind::kFrameCorrupt) {
    allowed.insert("percent");
  }
  if (f.kind == FaultKind::kFrameDelay) {
    allowed.insert({"delay_ms", "jitter_ms"});
  }
  if (f.kind == FaultKind::kBabbler) {
    allowed.insert({"id", "rate_hz"});
  }
  if (f.kind == FaultKind::kBusOff) {
    allowed.insert({"passive_s", "instance"});
  }
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (allowed.count(key) == 0U) {
      std::string list;
      for (const std::string& a : allowed) {
        list += (list.empty() ? "" : ", ") + a;
      }
      throw FieldError(field(key), "unknown field for " + f.unit.name() + " " + to_string(f.kind) +
                                       " (allowed: " + list + ")");
    }
  }

  const toml::node* start = t.get("start_s");
  if (start == nullptr) {
    throw FieldError(field("start_s"), "missing field");
  }
  f.start_s = number_at(*start, field("start_s"));
  if (f.start_s < 0.0) {
    throw FieldError(field("start_s"), "must not be negative");
  }
  if (const toml::node* d = t.get("duration_s"); d != nullptr) {
    if (f.kind == FaultKind::kSpike) {
      throw FieldError(field("duration_s"), "a spike is one sample: no duration");
    }
    f.duration_s = number_at(*d, field("duration_s"));
    if (!(f.duration_s > 0.0)) {
      throw FieldError(field("duration_s"),
                       "must be positive (leave it out for a fault that stays)");
    }
  } else if (f.kind == FaultKind::kSpike) {
    f.duration_s = 0.0;
  }

  if (per_channel) {
    bool any = false;
    for (std::size_t c = 0; c < channels; ++c) {
      const std::string key = std::string(channel_name(f.unit.kind, c)) + suffix;
      if (const toml::node* n = t.get(key); n != nullptr) {
        f.value[c] = number_at(*n, field(key));
        any = any || f.value[c] != 0.0;
      }
    }
    if (!any) {
      std::string list;
      for (std::size_t c = 0; c < channels; ++c) {
        list += (c == 0 ? "" : ", ") + std::string(channel_name(f.unit.kind, c)) + suffix;
      }
      throw FieldError(name, std::string(to_string(f.kind)) + " needs a non-zero " + list);
    }
  }
  if (f.kind == FaultKind::kNoise) {
    const toml::node* n = t.get("factor");
    if (n == nullptr) {
      throw FieldError(field("factor"), "missing field");
    }
    f.noise_factor = number_at(*n, field("factor"));
    if (!(f.noise_factor > 1.0)) {
      throw FieldError(field("factor"), "must be > 1 (times the configured noise)");
    }
  }
  if (f.kind == FaultKind::kFixDegraded) {
    const toml::node* n = t.get("method");
    const toml::node* h = t.get("hdop");
    if (n == nullptr && h == nullptr) {
      throw FieldError(field("method"),
                       "missing field (fix_degraded states a method, an hdop, or both)");
    }
    if (n != nullptr) {
      const std::string m = plant::io::text_at(*n, field("method"));
      protocol::GnssMethod method{};
      if (!protocol::gnss_method_from_string(m.c_str(), method)) {
        throw FieldError(field("method"),
                         "unknown method \"" + m + "\" (" + protocol::kGnssMethodNames + ")");
      }
      f.fix_method = static_cast<std::uint8_t>(method);
    }
    if (h != nullptr) {
      f.fix_hdop = number_at(*h, field("hdop"));
      if (!(f.fix_hdop >= 0.0 && f.fix_hdop <= 327.0)) {
        throw FieldError(field("hdop"), "must be within 0..327 (PGN 129029's HDOP field)");
      }
    }
  }
  if (f.kind == FaultKind::kLatency) {
    const toml::node* n = t.get("delay_s");
    if (n == nullptr) {
      throw FieldError(field("delay_s"), "missing field");
    }
    f.delay_s = number_at(*n, field("delay_s"));
    if (!(f.delay_s > 0.0 && f.delay_s <= 10.0)) {
      throw FieldError(field("delay_s"), "must be within (0, 10] s");
    }
  }
  if (address_fault) {
    const toml::node* n = t.get("address");
    if (n == nullptr) {
      throw FieldError(field("address"), "missing field");
    }
    const double a = number_at(*n, field("address"));
    if (!(a >= 0.0 && a <= 253.0) || a != std::floor(a)) {
      throw FieldError(field("address"), "expected an NMEA 2000 source address 0..253");
    }
    f.address = static_cast<std::uint8_t>(a);
  }
  parse_bus_params(t, f, field);
  if (const toml::node* n = t.get("ratio"); n != nullptr) {
    f.stuck_ratio = number_at(*n, field("ratio"));
    if (f.stuck_ratio < -1.0 || f.stuck_ratio > 1.0) {
      throw FieldError(field("ratio"), "must be within -1..1 (of the rated forward thrust)");
    }
  }
  f.label = name + " " + f.unit.name() + " " + to_string(f.kind);
  return f;
}

FaultTimeline parse_root(const toml::table& root, const std::string& name) {
  // The format first: a file of another kind is named as such, not by its first odd key.
  const toml::node* fmt = root.get("format");
  if (fmt == nullptr || fmt->as_string() == nullptr || fmt->as_string()->get() != kFormat) {
    throw FieldError("format",
                     std::string("expected \"") + kFormat + "\" (is this a fault timeline?)");
  }
  for (const auto& [k, v] : root) {
    const std::string key(k.str());
    if (key != "format" && key != "description" && key != "fault") {
      throw FieldError(key, "unknown field (format, description, [[fault]])");
    }
  }
  FaultTimeline tl{};
  tl.file = name;
  const toml::node* list = root.get("fault");
  if (list == nullptr) {
    return tl;  // no faults: a fault-free run, stated explicitly
  }
  const toml::array* a = list->as_array();
  if (a == nullptr) {
    throw FieldError("fault", "expected [[fault]] tables");
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table* t = a->get(i)->as_table();
    if (t == nullptr) {
      throw FieldError("fault[" + std::to_string(i) + "]", "expected a table");
    }
    tl.faults.push_back(parse_fault(*t, i));
  }
  return tl;
}

plant::LoadResult<FaultTimeline> parse_table(const toml::table& root, const std::string& name) {
  try {
    return parse_root(root, name);
  } catch (const FieldError& e) {
    return plant::io::load_error(name, root, e);
  }
}

}  // namespace

const char* to_string(UnitKind kind) {
  switch (kind) {
    case UnitKind::kGnss:
      return "gnss";
    case UnitKind::kGyro:
      return "gyro";
    case UnitKind::kRateOfTurn:
      return "rot";
    case UnitKind::kMru:
      return "mru";
    case UnitKind::kWind:
      return "wind";
    case UnitKind::kThruster:
      return "thruster";
    case UnitKind::kSensorBus:
      return "sensor_bus";
    case UnitKind::kControlBus:
      return "control_bus";
  }
  return "?";
}

std::string Unit::name() const {
  if (kind == UnitKind::kThruster) {
    return "thruster:" + thruster_id;
  }
  if (kind == UnitKind::kRateOfTurn || kind == UnitKind::kWind || is_bus(kind)) {
    return to_string(kind);
  }
  if (index == kAll) {
    return std::string(to_string(kind)) + "_all";
  }
  return std::string(to_string(kind)) + std::to_string(index + 1U);
}

const char* to_string(FaultKind kind) {
  for (const KindName& k : kKinds) {
    if (k.kind == kind) {
      return k.name;
    }
  }
  return "?";
}

bool is_thruster_fault(FaultKind kind) {
  switch (kind) {
    case FaultKind::kTrip:
    case FaultKind::kStuck:
    case FaultKind::kDriveOff:
    case FaultKind::kAzimuthStuck:
    case FaultKind::kFeedbackLost:
    case FaultKind::kFeedbackFrozen:
      return true;
    default:
      return false;
  }
}

bool is_bus_fault(FaultKind kind) {
  switch (kind) {
    case FaultKind::kFrameLoss:
    case FaultKind::kFrameDelay:
    case FaultKind::kFrameCorrupt:
    case FaultKind::kInterfaceDown:
    case FaultKind::kBabbler:
    case FaultKind::kBusOff:
      return true;
    default:
      return false;
  }
}

double bus_fault_held_until_s(const Fault& f, double drain_margin_s) {
  return f.kind == FaultKind::kFrameDelay
             ? f.end_s() + (f.bus.delay_ms + f.bus.jitter_ms) / 1000.0 + drain_margin_s
             : f.end_s();
}

bool bus_off_reached(const Fault& f, double t_s) {
  return f.kind == FaultKind::kBusOff && f.bus.passive_s < f.duration_s &&
         t_s >= f.start_s + f.bus.passive_s;
}

bool uses_qdisc(FaultKind kind) {
  return kind == FaultKind::kFrameLoss || kind == FaultKind::kFrameDelay ||
         kind == FaultKind::kFrameCorrupt;
}

std::string bus_faults_clash(const FaultTimeline& timeline, double drain_margin_s) {
  const std::vector<Fault>& all = timeline.faults;
  for (std::size_t x = 0; x < all.size(); ++x) {
    for (std::size_t y = x + 1U; y < all.size(); ++y) {
      const Fault& a = all[x];
      const Fault& b = all[y];
      if (!is_bus_fault(a.kind) || !is_bus_fault(b.kind) || a.unit.kind != b.unit.kind) {
        continue;
      }
      const bool overlap = a.start_s < bus_fault_held_until_s(b, drain_margin_s) &&
                           b.start_s < bus_fault_held_until_s(a, drain_margin_s);
      const bool clash = (uses_qdisc(a.kind) && uses_qdisc(b.kind)) ||
                         a.kind == FaultKind::kInterfaceDown ||
                         b.kind == FaultKind::kInterfaceDown ||
                         (a.kind == FaultKind::kBusOff && b.kind == FaultKind::kBusOff &&
                          a.bus.instance == b.bus.instance);
      if (overlap && clash) {
        return (timeline.file.empty() ? "" : timeline.file + ": ") + b.label + ": overlaps " +
               a.label +
               " on the same bus (one netem qdisc per interface; nothing beside a link down; one "
               "bus-off of a controller at a time)";
      }
    }
  }
  return "";
}

bool is_bus(UnitKind kind) {
  return kind == UnitKind::kSensorBus || kind == UnitKind::kControlBus;
}

std::size_t channel_count(UnitKind kind) {
  switch (kind) {
    case UnitKind::kGnss:
    case UnitKind::kMru:
    case UnitKind::kWind:
      return 2U;
    case UnitKind::kGyro:
    case UnitKind::kRateOfTurn:
      return 1U;
    case UnitKind::kThruster:
    case UnitKind::kSensorBus:
    case UnitKind::kControlBus:
      return 0U;
  }
  return 0U;
}

const char* channel_name(UnitKind kind, std::size_t channel) {
  switch (kind) {
    case UnitKind::kGnss:
      return channel == 0U ? "north_m" : "east_m";
    case UnitKind::kGyro:
      return "heading_deg";
    case UnitKind::kRateOfTurn:
      return "rate_deg_s";
    case UnitKind::kMru:
      return channel == 0U ? "roll_deg" : "pitch_deg";
    case UnitKind::kWind:
      return channel == 0U ? "speed_m_s" : "angle_deg";
    case UnitKind::kThruster:
    case UnitKind::kSensorBus:
    case UnitKind::kControlBus:
      break;
  }
  return "?";
}

plant::LoadResult<FaultTimeline> load_fault_timeline(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    return plant::io::parse_error(path, e);
  }
  return parse_table(root, path);
}

plant::LoadResult<FaultTimeline> parse_fault_timeline(const std::string& text,
                                                      const std::string& name) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    return plant::io::parse_error(name, e);
  }
  return parse_table(root, name);
}

}  // namespace dp::faults
