// Test support: a whole file as text ("" if it cannot be opened).
#pragma once

#include <cstdio>
#include <string>

namespace dp::test {

// C stdio: GCC's -Wnull-dereference flags istreambuf_iterator.
inline std::string read_text(const std::string& path) {
  std::string text;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
    std::fclose(f);
  }
  return text;
}

}  // namespace dp::test
