#include "sim_host/sil/bus_fault_channel.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/common/capacity.hpp"
#include "firmware/protocol/message_spec.hpp"

namespace dp::sil {
namespace {

using faults::Fault;
using faults::FaultKind;

TimeNs to_ns(double s) {
  return static_cast<TimeNs>(std::llround(s * 1e9));
}

}  // namespace

BusFaultChannel::BusFaultChannel(const faults::FaultTimeline& timeline, faults::UnitKind bus,
                                 std::uint64_t seed)
    : rng_(seed) {
  for (const Fault& f : timeline.faults) {
    if (faults::is_bus_fault(f.kind) && f.unit.kind == bus) {
      faults_.push_back(f);
      next_babble_ns_.push_back(to_ns(f.start_s));
    }
  }
}

const Fault* BusFaultChannel::active(FaultKind kind, double t_s) const noexcept {
  for (const Fault& f : faults_) {
    if (f.kind == kind && f.active_at(t_s)) {
      return &f;
    }
  }
  return nullptr;
}

bool BusFaultChannel::down_at(double t_s) const noexcept {
  return active(FaultKind::kInterfaceDown, t_s) != nullptr;
}

hal::CanBusState BusFaultChannel::port_state_at(double t_s, std::uint8_t instance) const noexcept {
  for (const Fault& f : faults_) {
    if (f.kind == FaultKind::kBusOff && f.bus.instance == instance && f.active_at(t_s)) {
      return faults::bus_off_reached(f, t_s) ? hal::CanBusState::kBusOff
                                             : hal::CanBusState::kErrorPassive;
    }
  }
  return hal::CanBusState::kActive;
}

std::uint8_t BusFaultChannel::side_of(std::size_t n, const hal::CanFrame& f) const noexcept {
  if (n == kNoSender || n >= kMaxSplitNodes) {
    return kTap;
  }
  if (n != split_.drives_node) {
    return split_.node_side[n];
  }
  // The drives' identifiers: command and its authenticator (to drive k), feedback and
  // heartbeat (from drive k). Anything else to the drives node: the near side.
  const std::uint32_t id = f.id;
  const std::uint32_t hb = protocol::kIdHeartbeatBase + protocol::kNodeThrusterBase;
  for (const std::uint32_t base : {protocol::kIdThrusterCommandBase,
                                   protocol::kIdThrusterCommandBase + protocol::kIdAuthOffset,
                                   protocol::kIdThrusterFeedbackBase, hb}) {
    if (!f.extended && id >= base && id < base + dp::kMaxThrusters) {
      return static_cast<std::uint8_t>((split_.far_drives >> (id - base)) & 1U);
    }
  }
  return 0U;
}

bool BusFaultChannel::reaches(const Carried& c, std::size_t receiver,
                              TimeNs now_ns) const noexcept {
  (void)now_ns;
  if (!split_.on) {
    return true;
  }
  const std::uint8_t from = side_of(c.sender, c.frame);
  const std::uint8_t to = side_of(receiver, c.frame);
  if (from == kTap || to == kTap || from == to) {
    return true;
  }
  ++split_blocked_;
  return false;
}

bool BusFaultChannel::carry(Carried& c, TimeNs now_ns) noexcept {
  ++counters_.carried;
  const double t_s = static_cast<double>(now_ns) * 1e-9;
  if (const Fault* f = active(FaultKind::kFrameLoss, t_s); f != nullptr) {
    if (uniform() * 100.0 < f->bus.percent) {
      ++counters_.lost;
      return false;
    }
  }
  if (const Fault* f = active(FaultKind::kFrameCorrupt, t_s); f != nullptr) {
    if (uniform() * 100.0 < f->bus.percent) {
      const std::uint32_t id_bits = c.frame.extended ? 29U : 11U;
      const auto bits = id_bits + 8U * c.frame.dlc;
      const auto bit =
          std::min(bits - 1U, static_cast<std::uint32_t>(uniform() * static_cast<double>(bits)));
      if (bit < id_bits) {
        c.frame.id ^= std::uint32_t{1U} << bit;
      } else {
        const std::uint32_t b = bit - id_bits;
        c.frame.data[b / 8U] = static_cast<std::uint8_t>(c.frame.data[b / 8U] ^ (1U << (b % 8U)));
      }
      ++counters_.corrupted;
    }
  }
  if (const Fault* f = active(FaultKind::kFrameDelay, t_s); f != nullptr) {
    const double delay_ms = f->bus.delay_ms + f->bus.jitter_ms * (2.0 * uniform() - 1.0);
    held_.push_back(Held{now_ns + to_ns(std::max(0.0, delay_ms) * 1e-3), order_++, c});
    std::push_heap(held_.begin(), held_.end(), Later{});
    ++counters_.delayed;
    return false;
  }
  return true;
}

bool BusFaultChannel::next_due(TimeNs now_ns, Carried& out) noexcept {
  if (!held_.empty() && held_.front().due_ns <= now_ns) {
    std::pop_heap(held_.begin(), held_.end(), Later{});
    out = held_.back().carried;
    held_.pop_back();
    return true;
  }
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const Fault& f = faults_[i];
    if (f.kind != FaultKind::kBabbler || next_babble_ns_[i] > now_ns ||
        !f.active_at(static_cast<double>(next_babble_ns_[i]) * 1e-9)) {
      continue;
    }
    out = Carried{};
    out.frame.id = f.bus.id;
    out.frame.extended = f.bus.extended;
    out.frame.dlc = 8U;
    for (std::uint8_t& b : out.frame.data) {
      b = static_cast<std::uint8_t>(rng_() & 0xFFU);
    }
    out.sender = kNoSender;
    next_babble_ns_[i] += to_ns(1.0 / f.bus.rate_hz);
    ++counters_.babbled;
    return true;
  }
  return false;
}

}  // namespace dp::sil
