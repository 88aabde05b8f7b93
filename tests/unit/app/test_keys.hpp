// Fixed keys for unit tests of the authenticated control bus (issue 16). Test data only: a
// ship's keys are made by dpfw-keygen on board and never stored in the repository.
#pragma once

#include "firmware/security/frame_auth.hpp"

namespace dp::test {

inline security::AuthKey test_operator_key() {
  return {0x6f, 0x70, 0x65, 0x72, 0x61, 0x74, 0x6f, 0x72,
          0x2d, 0x74, 0x65, 0x73, 0x74, 0x2d, 0x6b, 0x31};
}
inline security::AuthKey test_dpfw_key() {
  return {0x64, 0x70, 0x66, 0x77, 0x2d, 0x74, 0x65, 0x73,
          0x74, 0x2d, 0x6b, 0x65, 0x79, 0x2d, 0x6b, 0x32};
}

/// Puts the test keys into a node configuration. O(1).
template <class NodeConfig>
void use_test_keys(NodeConfig& cfg) {
  cfg.security.operator_key = test_operator_key();
  cfg.security.dpfw_key = test_dpfw_key();
}

}  // namespace dp::test
