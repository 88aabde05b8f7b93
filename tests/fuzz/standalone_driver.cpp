// Runs a libFuzzer target without libFuzzer (GCC builds, the asan preset): every file given on
// the command line, then a fixed number of pseudo-random inputs from a fixed seed, so the run
// is reproducible. A property violation aborts, and ctest reports the test as failed.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  long iterations = 20000;
  int files = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--iterations=", 0) == 0) {
      iterations = std::strtol(arg.c_str() + 13, nullptr, 10);
      continue;
    }
    std::ifstream f(arg, std::ios::binary);
    if (!f) {
      std::fprintf(stderr, "cannot read %s\n", arg.c_str());
      return 2;
    }
    const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(f),
                                          std::istreambuf_iterator<char>()};
    (void)LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
    ++files;
  }
  std::mt19937_64 rng{20261213U};
  std::vector<std::uint8_t> buf;
  for (long n = 0; n < iterations; ++n) {
    buf.resize(static_cast<std::size_t>(rng() % 600U));
    for (auto& b : buf) {
      b = static_cast<std::uint8_t>(rng());
    }
    (void)LLVMFuzzerTestOneInput(buf.data(), buf.size());
  }
  std::printf("%d corpus files and %ld random inputs: no property violated\n", files, iterations);
  return 0;
}
