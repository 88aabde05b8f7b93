// A small DBC reader for tests: messages (BO_) and their signals (SG_), enough to check the
// firmware's codec table against the committed DBC. Not for production use.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dp::test {

struct DbcSignal {
  std::string name;
  unsigned start_bit{0};
  unsigned length{0};
  bool little_endian{true};  // @1
  bool is_signed{false};     // -
  double factor{1.0};
  double offset{0.0};
  double minimum{0.0};
  double maximum{0.0};
  std::string unit;
};

struct DbcMessage {
  std::uint32_t id{0};  // without the extended flag
  bool extended{false};
  std::string name;
  unsigned dlc{0};
  std::string transmitter;
  std::vector<DbcSignal> signals;
  unsigned cycle_time_ms{0};  // BA_ "GenMsgCycleTime"; 0 when the DBC gives none (sporadic)
};

/// Parses the file; on any malformed BO_/SG_ line, returns false and says why in `error`.
bool parse_dbc_file(const std::string& path, std::vector<DbcMessage>& out, std::string& error);

}  // namespace dp::test
