// Fixed capacities of the system, shared by the layers that size arrays by them.
#pragma once

#include <cstddef>

namespace dp {

/// Thrusters per vessel: the control bus reserves 8 command and 8 feedback identifiers
/// (firmware/protocol/dp_can.dbc, 0x110-0x117 and 0x120-0x127), and the allocator, the encoder
/// and the plant size their arrays by this.
inline constexpr std::size_t kMaxThrusters = 8U;

}  // namespace dp
