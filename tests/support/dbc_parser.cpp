#include "tests/support/dbc_parser.hpp"

#include <fstream>
#include <regex>
#include <sstream>

namespace dp::test {

bool parse_dbc_file(const std::string& path, std::vector<DbcMessage>& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot open " + path;
    return false;
  }
  // BO_ <id> <name>: <dlc> <transmitter>
  const std::regex bo(R"(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)\s*$)");
  // SG_ <name> : <start>|<len>@<order><sign> (<factor>,<offset>) [<min>|<max>] "<unit>" <rx>
  const std::regex sg(
      R"(^\s*SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*\[([^|]+)\|([^\]]+)\]\s*"([^"]*)\"\s*(.*)$)");
  // BA_ "GenMsgCycleTime" BO_ <id> <ms>;
  const std::regex cycle(R"(^BA_\s+"GenMsgCycleTime"\s+BO_\s+(\d+)\s+(\d+)\s*;\s*$)");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::smatch m;
    if (line.rfind("BO_ ", 0) == 0) {
      if (!std::regex_match(line, m, bo)) {
        error = path + ":" + std::to_string(line_no) + ": malformed BO_ line";
        return false;
      }
      DbcMessage msg;
      const std::uint64_t raw_id = std::stoull(m[1].str());
      msg.extended = (raw_id & 0x8000'0000ULL) != 0;
      msg.id = static_cast<std::uint32_t>(raw_id & 0x7FFF'FFFFULL);
      msg.name = m[2].str();
      msg.dlc = static_cast<unsigned>(std::stoul(m[3].str()));
      msg.transmitter = m[4].str();
      out.push_back(std::move(msg));
    } else if (line.find("SG_ ") != std::string::npos && line.rfind("CM_", 0) != 0) {
      if (!std::regex_match(line, m, sg) || out.empty()) {
        error = path + ":" + std::to_string(line_no) + ": malformed SG_ line or SG_ outside BO_";
        return false;
      }
      DbcSignal s;
      s.name = m[1].str();
      s.start_bit = static_cast<unsigned>(std::stoul(m[2].str()));
      s.length = static_cast<unsigned>(std::stoul(m[3].str()));
      s.little_endian = m[4].str() == "1";
      s.is_signed = m[5].str() == "-";
      s.factor = std::stod(m[6].str());
      s.offset = std::stod(m[7].str());
      s.minimum = std::stod(m[8].str());
      s.maximum = std::stod(m[9].str());
      s.unit = m[10].str();
      out.back().signals.push_back(std::move(s));
    } else if (line.rfind("BA_ \"GenMsgCycleTime\" BO_", 0) == 0) {
      if (!std::regex_match(line, m, cycle)) {
        error = path + ":" + std::to_string(line_no) + ": malformed GenMsgCycleTime line";
        return false;
      }
      const std::uint64_t raw_id = std::stoull(m[1].str());
      bool found = false;
      for (DbcMessage& msg : out) {
        if ((msg.id | (msg.extended ? 0x8000'0000U : 0U)) == raw_id) {
          msg.cycle_time_ms = static_cast<unsigned>(std::stoul(m[2].str()));
          found = true;
        }
      }
      if (!found) {
        error = path + ":" + std::to_string(line_no) + ": GenMsgCycleTime of no message";
        return false;
      }
    }
  }
  return true;
}

}  // namespace dp::test
