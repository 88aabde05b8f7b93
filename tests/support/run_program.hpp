// Test support: runs a shell command line and returns its exit status and stdout (stderr goes
// where the command line sends it). Header-only; the tests of the host programs use it.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace dp::test {

struct ProgramResult {
  int status{-1};  ///< exit status; -1 if it could not start or did not exit normally
  std::string out;
};

inline ProgramResult run_program(const std::string& command_line) {
  ProgramResult r;
  FILE* p = popen(command_line.c_str(), "r");
  if (p == nullptr) {
    return r;
  }
  std::array<char, 1024> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p) != nullptr) {
    r.out += buf.data();
  }
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace dp::test
