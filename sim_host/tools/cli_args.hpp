// Tiny "--key value" command-line parser shared by the host tools (exceptions on bad input).
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace dp::tools {

class CliArgs {
 public:
  CliArgs(int argc, char** argv, const std::vector<std::string>& known) {
    for (int i = 1; i < argc; ++i) {
      const std::string key = argv[i];
      if (key == "--help" || key == "-h") {
        help_ = true;
        continue;
      }
      bool ok = false;
      for (const auto& k : known) {
        ok = ok || key == "--" + k;
      }
      if (!ok || i + 1 >= argc) {
        throw std::runtime_error("unknown option or missing value: " + key);
      }
      values_[key.substr(2)] = argv[++i];
    }
  }
  [[nodiscard]] bool help() const { return help_; }
  [[nodiscard]] bool has(const std::string& k) const { return values_.count(k) != 0; }
  [[nodiscard]] std::string str(const std::string& k, const std::string& def) const {
    return has(k) ? values_.at(k) : def;
  }
  [[nodiscard]] double num(const std::string& k, double def) const {
    if (!has(k)) {
      return def;
    }
    std::size_t used = 0;
    const double v = std::stod(values_.at(k), &used);
    if (used != values_.at(k).size()) {
      throw std::runtime_error("--" + k + ": not a number: " + values_.at(k));
    }
    return v;
  }
  /// Comma-separated numbers or a range "start:step:stop" (inclusive).
  [[nodiscard]] std::vector<double> list(const std::string& k, double def) const {
    if (!has(k)) {
      return {def};
    }
    const std::string s = values_.at(k);
    std::vector<double> out;
    if (s.find(':') != std::string::npos) {
      const auto a = s.find(':');
      const auto b = s.find(':', a + 1);
      if (b == std::string::npos) {
        throw std::runtime_error("--" + k + ": range must be start:step:stop");
      }
      const double start = std::stod(s.substr(0, a));
      const double step = std::stod(s.substr(a + 1, b - a - 1));
      const double stop = std::stod(s.substr(b + 1));
      if (!(step > 0.0) || stop < start) {
        throw std::runtime_error("--" + k + ": bad range " + s);
      }
      for (int i = 0; start + i * step <= stop + 1e-9 * step; ++i) {
        out.push_back(start + i * step);
      }
      return out;
    }
    std::size_t pos = 0;
    while (pos <= s.size()) {
      const auto comma = s.find(',', pos);
      out.push_back(std::stod(s.substr(pos, comma - pos)));
      if (comma == std::string::npos) {
        break;
      }
      pos = comma + 1;
    }
    return out;
  }

 private:
  std::map<std::string, std::string> values_;
  bool help_{false};
};

}  // namespace dp::tools
