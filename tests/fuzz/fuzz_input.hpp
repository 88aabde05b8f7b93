// A cursor over the fuzzer's bytes: takes integers and bytes off the front, zeros once empty,
// so every input, however short, is a valid test case.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

/// A property violation: says which one, then aborts so the fuzzer keeps the input.
#define DP_FUZZ_REQUIRE(cond)                                                            \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "%s:%d: property violated: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (false)

namespace dp::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) noexcept : data_{data}, size_{size} {}

  [[nodiscard]] bool empty() const noexcept { return pos_ >= size_; }

  std::uint8_t u8() noexcept { return pos_ < size_ ? data_[pos_++] : std::uint8_t{0}; }

  std::uint32_t u32() noexcept {
    std::uint32_t v = 0U;
    for (int i = 0; i < 4; ++i) {
      v = (v << 8U) | u8();
    }
    return v;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_{0U};
};

}  // namespace dp::fuzz
