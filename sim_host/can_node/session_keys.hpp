// Keys for an in-process run (lock-step SIL, dp-sim's dpnode backend, host tests): fresh random
// keys per run from the OS (std::random_device), held in memory only, so the simulated bus is
// authenticated exactly as the ship's (issue 16) with nothing to provision or leak.
#pragma once

#include <random>

#include "firmware/security/frame_auth.hpp"

namespace dp::sim {

struct BusKeys {
  security::AuthKey operator_key{};  ///< panel -> dpfw
  security::AuthKey dpfw_key{};      ///< dpfw -> drives
};

inline BusKeys session_keys() {
  std::random_device rd;
  BusKeys k;
  do {
    for (auto& b : k.operator_key) {
      b = static_cast<std::uint8_t>(rd());
    }
    for (auto& b : k.dpfw_key) {
      b = static_cast<std::uint8_t>(rd());
    }
  } while (!security::key_provisioned(k.operator_key) || !security::key_provisioned(k.dpfw_key));
  return k;
}

}  // namespace dp::sim
