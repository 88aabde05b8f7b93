#include "sim_host/station/bus_log.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <stdexcept>

#include "firmware/common/hex.hpp"

namespace dp::station {

bool parse_bus_log_line(const std::string& line, LoggedFrame& out, std::string& why) {
  // "(SECONDS.FRACTION) IFACE ID#DATA"
  if (line.size() < 4U || line[0] != '(') {
    why = "expected '(seconds.fraction) interface id#data'";
    return false;
  }
  const std::size_t close = line.find(')');
  if (close == std::string::npos) {
    why = "no ')' after the time";
    return false;
  }
  const std::string stamp = line.substr(1U, close - 1U);
  const std::size_t dot = stamp.find('.');
  if (dot == std::string::npos || dot == 0U || dot + 1U >= stamp.size() ||
      stamp.size() - dot - 1U > 9U) {
    why = "time '" + stamp + "' is not seconds.fraction (at most 9 decimals)";
    return false;
  }
  TimeNs seconds = 0;
  for (std::size_t i = 0; i < dot; ++i) {
    if (std::isdigit(static_cast<unsigned char>(stamp[i])) == 0 || seconds > 9'000'000'000LL) {
      why = "time '" + stamp + "' is not seconds.fraction";
      return false;
    }
    seconds = seconds * 10 + (stamp[i] - '0');
  }
  TimeNs fraction = 0;
  TimeNs scale = kNsPerS;
  for (std::size_t i = dot + 1U; i < stamp.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(stamp[i])) == 0) {
      why = "time '" + stamp + "' is not seconds.fraction";
      return false;
    }
    scale /= 10;
    fraction += (stamp[i] - '0') * scale;
  }
  out.time_ns = seconds * kNsPerS + fraction;

  std::size_t p = close + 1U;
  while (p < line.size() && line[p] == ' ') {
    ++p;
  }
  const std::size_t iface_end = line.find(' ', p);
  if (iface_end == std::string::npos || iface_end == p) {
    why = "no interface name";
    return false;
  }
  out.interface_name = line.substr(p, iface_end - p);
  p = iface_end;
  while (p < line.size() && line[p] == ' ') {
    ++p;
  }
  std::string body = line.substr(p);
  while (!body.empty() && (body.back() == ' ' || body.back() == '\r')) {
    body.pop_back();
  }
  const std::size_t hash = body.find('#');
  if (hash == std::string::npos) {
    why = "no '#' between identifier and data";
    return false;
  }
  if (hash + 1U < body.size() && (body[hash + 1U] == '#' || body[hash + 1U] == 'R')) {
    why = "remote or CAN FD frame";
    return false;
  }
  const std::string id_text = body.substr(0U, hash);
  if (id_text.size() != 3U && id_text.size() != 8U) {
    why = "identifier '" + id_text + "' is neither 3 (11-bit) nor 8 (29-bit) hex digits";
    return false;
  }
  std::uint32_t id = 0U;
  for (const char c : id_text) {
    const int v = hex_digit(c);
    if (v < 0) {
      why = "identifier '" + id_text + "' is not hex";
      return false;
    }
    id = (id << 4U) | static_cast<std::uint32_t>(v);
  }
  const std::string data = body.substr(hash + 1U);
  if (data.size() % 2U != 0U || data.size() > std::size_t{2U} * hal::kCanMaxDlc) {
    why = "data '" + data + "' is not 0 to 8 bytes of hex";
    return false;
  }
  out.frame = hal::CanFrame{};
  out.frame.id = id;
  out.frame.extended = id_text.size() == 8U;
  out.frame.dlc = static_cast<std::uint8_t>(data.size() / 2U);
  for (std::size_t i = 0; i < out.frame.dlc; ++i) {
    const int hi = hex_digit(data[2U * i]);
    const int lo = hex_digit(data[2U * i + 1U]);
    if (hi < 0 || lo < 0) {
      why = "data '" + data + "' is not hex";
      return false;
    }
    out.frame.data[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  if (!out.frame.valid()) {
    why = "identifier '" + id_text + "' does not fit its format";
    return false;
  }
  return true;
}

std::vector<LoggedFrame> read_bus_log(const std::string& path, BusLogCounts& counts) {
  counts = BusLogCounts{};
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(path + ": cannot read the file");
  }
  std::vector<LoggedFrame> frames;
  std::string line;
  std::string why;
  while (std::getline(in, line)) {
    ++counts.lines;
    if (line.empty() || line[0] == '#' || line == "\r") {
      ++counts.blank;
      continue;
    }
    LoggedFrame f;
    if (!parse_bus_log_line(line, f, why)) {
      if (why == "remote or CAN FD frame") {
        ++counts.remote_or_fd;
        continue;
      }
      std::string where = path;
      where += ":" + std::to_string(counts.lines) + ": ";
      where += why;
      throw std::runtime_error(where);
    }
    if (!frames.empty() && f.time_ns < frames.back().time_ns) {
      ++counts.out_of_order;
    }
    frames.push_back(std::move(f));
  }
  if (counts.out_of_order > 0U) {
    std::stable_sort(frames.begin(), frames.end(), [](const LoggedFrame& a, const LoggedFrame& b) {
      return a.time_ns < b.time_ns;
    });
  }
  counts.frames = frames.size();
  return frames;
}

}  // namespace dp::station
