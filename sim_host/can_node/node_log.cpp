#include "sim_host/can_node/node_log.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace dp::sim {

namespace {

constexpr std::string_view kHex = "0123456789ABCDEF";

void append_double(std::string& s, double v) {
  std::array<char, 32> buf{};
  const auto r =
      std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::general, 10);
  s.append(buf.data(), r.ptr);
}

template <typename T>
void append_int(std::string& s, T v) {
  std::array<char, 24> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  s.append(buf.data(), r.ptr);
}

void append_vec(std::string& s, const plant::Vector6& v) {
  for (int i = 0; i < 6; ++i) {
    s.push_back(',');
    append_double(s, v[i]);
  }
}

double plant_seconds(const PlantNode& node, TimeNs t) {
  return static_cast<double>(t - node.origin_ns()) * 1e-9;
}

void append_times(std::string& s, const PlantNode& node, TimeNs t) {
  append_double(s, plant_seconds(node, t));
  s.push_back(',');
  append_double(s, static_cast<double>(t) * 1e-9);
}

std::string vec_header(const char* prefix, const char* lin_unit, const char* ang_unit) {
  static constexpr std::array<const char*, 6> kAxes = {"x", "y", "z", "k", "m", "n"};
  std::string h;
  for (std::size_t i = 0; i < kAxes.size(); ++i) {
    h.append(",").append(prefix).append("_").append(kAxes[i]).append("_");
    h.append(i < 3 ? lin_unit : ang_unit);
  }
  return h;
}

}  // namespace

std::string candump_line(TimeNs time_ns, std::string_view interface_name,
                         const hal::CanFrame& frame) {
  std::string s;
  s.reserve(64);
  const TimeNs t = time_ns < 0 ? 0 : time_ns;
  std::array<char, 40> ts{};
  std::snprintf(ts.data(), ts.size(), "(%010lld.%06lld) ", static_cast<long long>(t / kNsPerS),
                static_cast<long long>((t % kNsPerS) / kNsPerUs));
  s += ts.data();
  s += interface_name;
  s.push_back(' ');
  const int digits = frame.extended ? 8 : 3;
  for (int i = digits - 1; i >= 0; --i) {
    s.push_back(kHex[(frame.id >> (4 * i)) & 0xFU]);
  }
  s.push_back('#');
  for (std::size_t i = 0; i < frame.dlc && i < frame.data.size(); ++i) {
    s.push_back(kHex[frame.data[i] >> 4U]);
    s.push_back(kHex[frame.data[i] & 0xFU]);
  }
  s.push_back('\n');
  return s;
}

BufferedFile::BufferedFile(const std::string& path, std::size_t block_bytes)
    : path_{path}, file_{std::fopen(path.c_str(), "w")}, block_bytes_{block_bytes} {
  if (file_ == nullptr) {
    throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  }
  active_.reserve(block_bytes_ + 4096U);
  writer_ = std::thread([this] { run(); });
}

BufferedFile::~BufferedFile() {
  flush();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  writer_.join();
  std::fclose(file_);
}

void BufferedFile::write(std::string_view text) {
  active_.append(text);
  if (active_.size() >= block_bytes_) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_.append(active_);
    }
    active_.clear();
    cv_.notify_one();
  }
}

void BufferedFile::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  pending_.append(active_);
  active_.clear();
  cv_.notify_one();
  done_cv_.wait(lock, [this] { return pending_.empty() && !writing_; });
  if (std::fflush(file_) != 0) {
    failed_ = true;
  }
}

void BufferedFile::run() {
  std::string block;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || !pending_.empty(); });
    if (pending_.empty() && stop_) {
      return;
    }
    block.swap(pending_);
    writing_ = true;
    lock.unlock();
    if (std::fwrite(block.data(), 1, block.size(), file_) != block.size()) {
      failed_ = true;
    }
    block.clear();
    lock.lock();
    writing_ = false;
    done_cv_.notify_all();
  }
}

PlantNodeLogger::PlantNodeLogger(PlantNode& node, const LogOptions& options)
    : node_{node}, options_{options} {
  std::error_code ec;
  std::filesystem::create_directories(options.dir, ec);
  if (ec) {
    throw std::runtime_error("cannot create log directory " + options.dir + ": " + ec.message());
  }
  const std::filesystem::path dir{options.dir};
  const plant::Plant& plant = node.plant();
  if (options.csv) {
    truth_ = std::make_unique<BufferedFile>((dir / "truth.csv").string());
    truth_->write(
        "time_s,clock_s,north_m,east_m,down_m,roll_rad,pitch_rad,yaw_rad,u_m_s,v_m_s,w_m_s,"
        "p_rad_s,q_rad_s,r_rad_s" +
        vec_header("tau_thr", "N", "Nm") + vec_header("tau_wind", "N", "Nm") +
        vec_header("tau_wave1", "N", "Nm") + vec_header("tau_drift", "N", "Nm") +
        vec_header("tau_ext", "N", "Nm") +
        ",current_north_m_s,current_east_m_s,wind_north_m_s,wind_east_m_s,wave_elevation_m\n");
    sensors_ = std::make_unique<BufferedFile>((dir / "sensors.csv").string());
    sensors_->write(
        "time_s,clock_s,sensor,index,source_address,available,latitude_deg,longitude_deg,"
        "heading_rad,rate_rad_s,roll_rad,pitch_rad,wind_speed_m_s,wind_angle_rad\n");
    commands_ = std::make_unique<BufferedFile>((dir / "commands.csv").string());
    commands_->write(
        "time_s,clock_s,thruster,accepted,e2e_state,enable,demand_ratio,azimuth_rad\n");
    thrusters_ = std::make_unique<BufferedFile>((dir / "thrusters.csv").string());
    std::string h = "time_s,clock_s";
    for (std::size_t k = 0; k < plant.thruster_count(); ++k) {
      const std::string p = "t" + std::to_string(k) + "_" + plant.thruster(k).spec().id;
      for (const char* column : {"_command_fresh", "_demand_ratio", "_demand_N",
                                 "_demand_azimuth_rad", "_thrust_N", "_azimuth_rad", "_fault"}) {
        h.append(",").append(p).append(column);
      }
    }
    h += "\n";
    thrusters_->write(h);
  }
  if (options.record_bus) {
    bus_ = std::make_unique<BufferedFile>((dir / "bus.log").string());
    node.set_frame_observer([this](protocol::Bus bus, const hal::CanFrame& f, TimeNs t,
                                   bool /*transmitted*/) {
      bus_->write(candump_line(
          t, bus == protocol::Bus::kSensor ? options_.sensor_interface : options_.control_interface,
          f));
      ++bus_frames_;
    });
  }
}

PlantNodeLogger::~PlantNodeLogger() {
  node_.set_frame_observer(nullptr);
  flush();
}

void PlantNodeLogger::flush() {
  for (auto* f : {truth_.get(), sensors_.get(), commands_.get(), thrusters_.get(), bus_.get()}) {
    if (f != nullptr) {
      f->flush();
    }
  }
}

void PlantNodeLogger::log_step(TimeNs now_ns) {
  if (!options_.csv) {
    return;
  }
  const plant::Plant& plant = node_.plant();
  const plant::VesselTruth& t = plant.truth();
  std::string& r = row_;
  r.clear();
  append_times(r, node_, now_ns);
  append_vec(r, t.eta);
  append_vec(r, t.nu);
  append_vec(r, t.tau_thrusters_N);
  append_vec(r, t.tau_wind_N);
  append_vec(r, t.tau_wave_first_order_N);
  append_vec(r, t.tau_wave_drift_N);
  append_vec(r, t.tau_external_N);
  for (const double v : {t.current_ned_m_s[0], t.current_ned_m_s[1], t.wind_ned_m_s[0],
                         t.wind_ned_m_s[1], t.wave_elevation_m}) {
    r.push_back(',');
    append_double(r, v);
  }
  r.push_back('\n');
  truth_->write(r);

  r.clear();
  append_times(r, node_, now_ns);
  for (std::size_t k = 0; k < node_.thruster_count(); ++k) {
    const DriveState& d = node_.drive(k);
    const plant::Thruster& th = plant.thruster(k);
    r += d.command_fresh ? ",1" : ",0";
    for (const double v :
         {d.demand_ratio, d.demand_N, d.azimuth_rad, th.thrust_N(), th.azimuth_rad()}) {
      r.push_back(',');
      append_double(r, v);
    }
    r.push_back(',');
    append_int(r, static_cast<int>(th.fault()));
  }
  r.push_back('\n');
  thrusters_->write(r);

  for (const PublishedSample& s : node_.published_samples()) {
    r.clear();
    append_times(r, node_, s.time_ns);
    r += ",";
    r += to_string(s.kind);
    r.push_back(',');
    append_int(r, s.index);
    r.push_back(',');
    append_int(r, static_cast<int>(s.source));
    r += s.available ? ",1" : ",0";
    // latitude, longitude, heading, rate, roll, pitch, wind speed, wind angle
    std::array<std::string, 8> cells;
    auto put = [&cells](std::size_t i, double v) {
      std::string c;
      append_double(c, v);
      cells[i] = c;
    };
    switch (s.kind) {
      case faults::UnitKind::kGnss:
        put(0, s.a);
        put(1, s.b);
        break;
      case faults::UnitKind::kGyro:
        put(2, s.a);
        break;
      case faults::UnitKind::kRateOfTurn:
        put(3, s.a);
        break;
      case faults::UnitKind::kMru:
        put(4, s.a);
        put(5, s.b);
        break;
      case faults::UnitKind::kWind:
        put(6, s.a);
        put(7, s.b);
        break;
      case faults::UnitKind::kThruster:  // not a sensor sample
      case faults::UnitKind::kSensorBus:
      case faults::UnitKind::kControlBus:
        break;
    }
    for (const auto& c : cells) {
      r.push_back(',');
      r += c;
    }
    r.push_back('\n');
    sensors_->write(r);
  }
  for (const ReceivedCommand& c : node_.received_commands()) {
    r.clear();
    append_times(r, node_, c.time_ns);
    r.push_back(',');
    append_int(r, c.thruster);
    r += c.accepted ? ",1," : ",0,";
    r += protocol::to_string(c.e2e);
    r += c.enable ? ",1," : ",0,";
    append_double(r, c.demand_ratio);
    r.push_back(',');
    append_double(r, c.azimuth_rad);
    r.push_back('\n');
    commands_->write(r);
  }
}

}  // namespace dp::sim
