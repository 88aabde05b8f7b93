// FrameDecoder: the "decode, validate" stage of the cycle. Turns received frames of both buses
// into typed samples in Inputs, and accounts for every frame it does not use.
//
// Sensor bus: NMEA 2000 PGNs matched by PGN through the sensor registry (sensor_registry.hpp);
// the source address selects the unit (redundant GNSS and gyros) from the device's configured
// addresses, or from its NAME's address claim (PGN 60928, address_book.hpp). Fields coded "not
// available" or "error" make the sample unusable (counted), never a zero.
// Control bus: thruster feedback and operator command pass their E2E check first; data is used
// only while its source is valid. Heartbeats are recorded per node.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/app/address_book.hpp"
#include "firmware/app/field_reader.hpp"
#include "firmware/app/inputs.hpp"
#include "firmware/app/sensor_registry.hpp"
#include "firmware/protocol/e2e.hpp"
#include "firmware/protocol/fast_packet.hpp"
#include "firmware/protocol/sid_sequence.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/can/can_frame.hpp"

namespace dp::app {

/// Every unit of every device kind not fitted. O(1).
[[nodiscard]] constexpr std::array<SourceAddresses, kMaxSensorDevices> no_sources() noexcept {
  std::array<SourceAddresses, kMaxSensorDevices> out{};
  for (SourceAddresses& a : out) {
    a.fill(kNoSource);
  }
  return out;
}

struct DecoderConfig {
  /// Which sensors exist and how they decode; must outlive the decoder.
  const SensorRegistry* sensors{&builtin_sensor_registry()};
  /// Source address per unit, per device row of `sensors` (kGnssDevice, ...); units beyond the
  /// row's count stay kNoSource.
  std::array<SourceAddresses, kMaxSensorDevices> sources{no_sources()};
  /// NAME per unit (0: bound by its address only): a unit bound by NAME follows its device's
  /// address claims (address_book.hpp); `sources` is then the address it is expected at.
  SensorNames names{};
  std::size_t thruster_count{0U};         ///< feedback frames 0..count-1 are expected
  TimeNs e2e_timeout_ns{500 * kNsPerMs};  ///< per-source E2E timeout
  std::uint8_t e2e_max_delta{2U};
  std::uint8_t e2e_sync_frames{2U};
  /// A redundant pair: the peer's DpRedundancy identifier (protocol::kIdDpRedundancyBase + its
  /// instance), whose state and whose DpDatum are then decoded; 0: a single instance.
  std::uint32_t peer_state_id{0U};

  /// True if some unit of `device` has an address. O(units).
  [[nodiscard]] bool fitted(std::size_t device) const noexcept;
};

/// Counts every frame not used; the field counters (not_available, field_error, out_of_range)
/// come from FieldCounters.
struct DecoderCounters : FieldCounters {
  EventCounter frames;               ///< every frame offered
  EventCounter unknown_id;           ///< not in the DBC table
  EventCounter wrong_bus;            ///< a known frame on the other bus
  EventCounter wrong_length;         ///< DLC differs from the DBC
  EventCounter unknown_source;       ///< sensor frame from an unconfigured source address
  EventCounter e2e_rejected;         ///< control frame not accepted by its E2E receiver
  EventCounter e2e_not_yet_valid;    ///< E2E ok but the source is still synchronising
  EventCounter unexpected_thruster;  ///< feedback for a thruster index beyond thruster_count
  EventCounter not_for_us;           ///< valid frames this node sends itself (echo) or ignores
  EventCounter alert_acks_dropped;   ///< acknowledgements beyond kMaxAlertAcksPerCycle per cycle
  /// OperatorCommands that replaced one the cycle had not taken yet (the later one wins: two
  /// panels, or a panel's repetition inside one cycle).
  EventCounter operator_commands_superseded;
  EventCounter gnss_quality;            ///< PGN 129029 packets taken (a GNSS unit's fix quality)
  EventCounter gnss_quality_refused;    ///< PGN 129029 whole but not decodable (length, fields)
  EventCounter peer_states;             ///< a pair: the peer's DpRedundancy states taken
  EventCounter peer_states_via_sensor;  ///< the same, from the second path (the sensor bus)
  // Sensor frames with a SID (protocol/sid_sequence.hpp), per known source: what the bus's
  // frame-loss check judges (frame_loss_check.hpp). Not frames dropped by the decoder.
  EventCounter sid_received;   ///< frames in a trusted SID sequence
  EventCounter sid_lost;       ///< frames missing from one (past the reorder window)
  EventCounter sid_reordered;  ///< late frames that filled a gap
  EventCounter sid_resyncs;    ///< steps too large to count (an outage, a device restart)
  EventCounter receive_gaps;   ///< this node's receive queue overflowed (on_receive_gap)
};

class FrameDecoder {
 public:
  /// Validates the configuration (a valid sensor registry, no source address twice within a
  /// device, no address beyond a device's unit count, thruster_count <= 8) and sets up one
  /// E2E receiver per control source. O(thrusters + registry size^2).
  Status init(const DecoderConfig& config) noexcept;

  /// Decodes one frame received on `bus` into `inputs`. kOk if used; kInvalidArgument if
  /// rejected (and counted). O(registry messages + messages in the table) for the lookup,
  /// O(signals) to decode.
  Status decode(const hal::CanRxFrame& rx, protocol::Bus bus, Inputs& inputs) noexcept;

  /// A pair's second path: the peer's DpRedundancy state received on the sensor bus (its
  /// authenticator verified by the caller), decoded into Inputs::peer_via_sensor with its own E2E
  /// receiver. Anything else is refused (not_for_us). O(signals).
  Status decode_peer_state_via_sensor(const hal::CanRxFrame& rx, Inputs& inputs) noexcept;

  /// Once per cycle: E2E timeouts of silent control sources. O(thrusters).
  void poll(TimeNs now_ns) noexcept;

  /// The receive queue of `bus` dropped frames before the next one (CanRxFrame::after_overflow):
  /// every sequence on it starts again (E2E receivers, SID sequences), so a gap of unknown
  /// length is neither accepted in sequence nor counted as bus loss. O(thrusters + sensors).
  void on_receive_gap(protocol::Bus bus) noexcept;

  [[nodiscard]] const DecoderCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const protocol::E2eReceiver& thruster_e2e(std::size_t index) const noexcept {
    return thruster_rx_[index];
  }
  [[nodiscard]] const protocol::E2eReceiver& operator_e2e() const noexcept { return operator_rx_; }
  [[nodiscard]] const protocol::E2eReceiver& alert_ack_e2e() const noexcept { return ack_rx_; }
  /// The control bus's sequenced frames (the E2E streams: thruster feedback, operator command,
  /// a pair's peer state): frames accepted in sequence, and frames their counters say were
  /// lost. Totals, never decreasing. O(thrusters).
  void control_sequence_totals(std::uint64_t& received, std::uint64_t& lost) const noexcept;
  /// Which address each sensor unit sends from now, from the address claims. O(1).
  [[nodiscard]] const AddressBook& address_book() const noexcept { return address_book_; }
  /// AddressBook::take_conflict_events. O(1).
  [[nodiscard]] std::uint32_t take_address_conflicts() noexcept {
    return address_book_.take_conflict_events();
  }
  /// PGN 129029's fast-packet reassembly (its drops are counted there). O(1).
  [[nodiscard]] const protocol::FastPacketAssembler& fast_packets() const noexcept {
    return fast_packets_;
  }

 private:
  Status decode_sensor(std::size_t entry, const hal::CanRxFrame& rx, Inputs& in) noexcept;
  Status decode_control(const protocol::MessageSpec& m, const hal::CanRxFrame& rx,
                        Inputs& in) noexcept;
  Status accept_e2e(protocol::E2eReceiver& receiver, const hal::CanRxFrame& rx) noexcept;
  /// DpRedundancy's fields into `out`, after `receiver` accepted the frame. O(signals).
  Status decode_peer_state(FieldReader& f, const hal::CanRxFrame& rx,
                           protocol::E2eReceiver& receiver, Slot<PeerState>& out) noexcept;
  /// A frame of PGN 129029 from a GNSS unit: reassembled, decoded into Inputs::gnss_quality.
  Status decode_gnss_quality(const hal::CanRxFrame& rx, Inputs& in) noexcept;

  DecoderConfig config_{};
  bool initialised_{false};
  std::array<const protocol::MessageSpec*, kMaxSensorMessages> sensor_layouts_{};
  std::array<const protocol::SignalSpec*, kMaxSensorMessages> sid_signals_{};  ///< or nullptr
  std::array<std::array<protocol::SidSequence, kMaxSensorUnits>, kMaxSensorMessages> sid_{};
  std::array<protocol::E2eReceiver, dp::kMaxThrusters> thruster_rx_{};
  protocol::E2eReceiver operator_rx_{};
  protocol::E2eReceiver ack_rx_{};
  protocol::E2eReceiver peer_rx_{};
  protocol::E2eReceiver peer_sensor_rx_{};  ///< the peer's state on the second path
  protocol::E2eReceiver peer_datum_rx_{};
  protocol::FastPacketAssembler fast_packets_{};
  AddressBook address_book_{};
  DecoderCounters counters_{};
};

}  // namespace dp::app
