#include "firmware/security/siphash.hpp"

namespace dp::security {
namespace {

constexpr std::uint64_t rotl(std::uint64_t x, int b) noexcept {
  return (x << b) | (x >> (64 - b));
}

constexpr std::uint64_t load_le64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0U;
  for (int i = 7; i >= 0; --i) {
    v = (v << 8U) | p[i];
  }
  return v;
}

struct SipState {
  std::uint64_t v0;
  std::uint64_t v1;
  std::uint64_t v2;
  std::uint64_t v3;

  constexpr void round() noexcept {
    v0 += v1;
    v1 = rotl(v1, 13);
    v1 ^= v0;
    v0 = rotl(v0, 32);
    v2 += v3;
    v3 = rotl(v3, 16);
    v3 ^= v2;
    v0 += v3;
    v3 = rotl(v3, 21);
    v3 ^= v0;
    v2 += v1;
    v1 = rotl(v1, 17);
    v1 ^= v2;
    v2 = rotl(v2, 32);
  }

  constexpr void compress(std::uint64_t m) noexcept {  // c = 2 rounds per message word
    v3 ^= m;
    round();
    round();
    v0 ^= m;
  }
};

}  // namespace

std::uint64_t siphash24(const SipKey& key, const std::uint8_t* data, std::size_t len) noexcept {
  const std::uint64_t k0 = load_le64(key.data());
  const std::uint64_t k1 = load_le64(key.data() + 8);
  // The initialisation constants spell "somepseudorandomlygeneratedbytes".
  SipState s{k0 ^ 0x736f6d6570736575ULL, k1 ^ 0x646f72616e646f6dULL, k0 ^ 0x6c7967656e657261ULL,
             k1 ^ 0x7465646279746573ULL};
  const std::size_t full = len - (len % 8U);
  for (std::size_t i = 0; i < full; i += 8U) {
    s.compress(load_le64(data + i));
  }
  // Last word: the remaining 0-7 bytes, and the length's low byte in the top byte.
  std::uint64_t last = static_cast<std::uint64_t>(len & 0xFFU) << 56U;
  for (std::size_t i = 0; i < len % 8U; ++i) {
    last |= static_cast<std::uint64_t>(data[full + i]) << (8U * i);
  }
  s.compress(last);
  s.v2 ^= 0xFFU;
  for (int r = 0; r < 4; ++r) {  // d = 4 finalisation rounds
    s.round();
  }
  return s.v0 ^ s.v1 ^ s.v2 ^ s.v3;
}

}  // namespace dp::security
