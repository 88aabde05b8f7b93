// BusFaultChannel (sim_host/sil/bus_fault_channel.hpp): the SIL's bus faults on a memory bus
// mean what the HIL's netem and cangen make of them (issue 13).
#include "sim_host/sil/bus_fault_channel.hpp"

#include <gtest/gtest.h>

#include <bitset>
#include <cmath>
#include <vector>

#include "firmware/protocol/message_spec.hpp"
#include "hal/can/memory_bus.hpp"

namespace dp::sil {
namespace {

using faults::Fault;
using faults::FaultKind;
using faults::UnitKind;
using Segment = hal::MemoryBusSegment<3, 4096>;

constexpr TimeNs kMs = 1'000'000;

Fault bus_fault(UnitKind bus, FaultKind kind, double start_s, double duration_s) {
  Fault f;
  f.unit.kind = bus;
  f.kind = kind;
  f.start_s = start_s;
  f.duration_s = duration_s;
  return f;
}

struct Rig {
  explicit Rig(const faults::FaultTimeline& tl, UnitKind bus = UnitKind::kSensorBus)
      : channel(tl, bus, 7U) {
    EXPECT_EQ(seg.attach(sender), Status::kOk);
    EXPECT_EQ(seg.attach(receiver), Status::kOk);
    seg.set_channel(&channel);
  }
  // One frame per call, its data the sequence number n, delivered at now.
  void send(std::uint32_t n, TimeNs now_ns) {
    hal::CanFrame f{};
    f.id = 0x100;
    f.dlc = 4;
    for (std::size_t i = 0; i < 4; ++i) f.data[i] = static_cast<std::uint8_t>(n >> (8U * i));
    ASSERT_EQ(sender.send(f, now_ns + 1000 * kMs), Status::kOk);
    seg.deliver(now_ns);
  }
  // Frames 0..count-1, one every 10 ms from t = 0, each delivered when sent.
  void send_stream(std::uint32_t count) {
    for (std::uint32_t n = 0; n < count; ++n) send(n, static_cast<TimeNs>(n) * 10 * kMs);
  }
  std::vector<hal::CanRxFrame> received() {
    std::vector<hal::CanRxFrame> out;
    hal::CanRxFrame r{};
    while (receiver.receive(r) == Status::kOk) out.push_back(r);
    return out;
  }
  Segment seg;
  Segment::Node sender, receiver;
  BusFaultChannel channel;
};

std::uint32_t number(const hal::CanFrame& f) {
  return std::uint32_t{f.data[0]} | (std::uint32_t{f.data[1]} << 8U) |
         (std::uint32_t{f.data[2]} << 16U) | (std::uint32_t{f.data[3]} << 24U);
}

TEST(BusFaultChannel, LosesItsShareOnlyWhileTheFaultHolds) {
  faults::FaultTimeline tl;
  tl.faults.push_back(bus_fault(UnitKind::kSensorBus, FaultKind::kFrameLoss, 1.0, 10.0));
  tl.faults[0].bus.percent = 30.0;
  Rig rig(tl);
  rig.send_stream(1200);
  const std::vector<hal::CanRxFrame> got = rig.received();
  std::size_t before = 0, during = 0, after = 0;
  for (const hal::CanRxFrame& r : got) {
    const std::uint32_t n = number(r.frame);
    (n < 100 ? before : n < 1100 ? during : after)++;
  }
  EXPECT_EQ(before, 100U);
  EXPECT_EQ(after, 100U);
  // 1000 draws at 70 %: 700 +- 14.5 (1 sigma); 5 sigma either side.
  EXPECT_NEAR(static_cast<double>(during), 700.0, 73.0);
  EXPECT_EQ(rig.channel.counters().lost, 1000U - during);
  EXPECT_EQ(rig.channel.counters().carried, 1200U);
}

TEST(BusFaultChannel, ADelayHoldsFramesAndItsJitterReordersThem) {
  faults::FaultTimeline tl;
  tl.faults.push_back(bus_fault(UnitKind::kSensorBus, FaultKind::kFrameDelay, 0.0, 1.0));
  tl.faults[0].bus.delay_ms = 100.0;
  tl.faults[0].bus.jitter_ms = 50.0;
  Rig rig(tl);
  // A frame every 10 ms for 1.2 s, delivered every 10 ms: frames sent in the last 150 ms of the
  // fault are still held when it ends and must come out, late, not be dropped.
  rig.send_stream(120);
  for (TimeNs t = 1200 * kMs; t <= 1400 * kMs; t += 10 * kMs) rig.seg.deliver(t);
  const std::vector<hal::CanRxFrame> got = rig.received();
  ASSERT_EQ(got.size(), 120U) << "nothing lost";
  int reordered = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const std::uint32_t n = number(got[i].frame);
    const TimeNs sent = static_cast<TimeNs>(n) * 10 * kMs;
    const TimeNs late = got[i].timestamp_ns - sent;
    if (n < 100) {  // sent while the delay held
      EXPECT_GE(late, 50 * kMs) << n;
      EXPECT_LE(late, 160 * kMs) << n;  // 150 ms, and the 10 ms delivery step
    } else {
      EXPECT_EQ(late, 0) << n;
    }
    if (i > 0 && n < number(got[i - 1].frame)) ++reordered;
  }
  EXPECT_GT(reordered, 10) << "a 50 ms jitter on a 10 ms stream reorders";
  EXPECT_EQ(rig.channel.counters().delayed, 100U);
}

TEST(BusFaultChannel, CorruptionFlipsOneBitOfTheIdentifierOrTheData) {
  faults::FaultTimeline tl;
  tl.faults.push_back(bus_fault(UnitKind::kControlBus, FaultKind::kFrameCorrupt, 0.0, 100.0));
  tl.faults[0].bus.percent = 100.0;
  Rig rig(tl, UnitKind::kControlBus);
  int id_flips = 0;
  for (std::uint32_t n = 0; n < 400; ++n) {
    rig.send(0xA5A5A5A5U, static_cast<TimeNs>(n) * 10 * kMs);
    const std::vector<hal::CanRxFrame> got = rig.received();
    ASSERT_EQ(got.size(), 1U);
    const hal::CanFrame& f = got[0].frame;
    const auto flipped =
        std::bitset<32>(f.id ^ 0x100U).count() + std::bitset<32>(number(f) ^ 0xA5A5A5A5U).count();
    EXPECT_EQ(flipped, 1U);
    EXPECT_TRUE(f.valid());
    id_flips += f.id != 0x100U ? 1 : 0;
  }
  // 11 of the 43 bits are the identifier's: about a quarter (102 +- 9 of 400).
  EXPECT_GT(id_flips, 60);
  EXPECT_LT(id_flips, 150);
  EXPECT_EQ(rig.channel.counters().corrupted, 400U);
}

TEST(BusFaultChannel, ABabblerFloodsItsIdentifierAtItsRateToEveryNode) {
  faults::FaultTimeline tl;
  tl.faults.push_back(bus_fault(UnitKind::kControlBus, FaultKind::kBabbler, 1.0, 2.0));
  tl.faults[0].bus.id = 0x001;
  tl.faults[0].bus.rate_hz = 2000.0;
  Rig rig(tl, UnitKind::kControlBus);
  for (TimeNs t = 0; t <= 4000 * kMs; t += 100 * kMs) rig.seg.deliver(t);
  const std::size_t to_receiver = rig.received().size();
  hal::CanRxFrame r{};
  std::size_t to_sender = 0;
  while (rig.sender.receive(r) == Status::kOk) {
    EXPECT_EQ(r.frame.id, 0x001U);
    ++to_sender;
  }
  EXPECT_EQ(to_receiver, 4000U);  // 2 s at 2000 frames/s
  EXPECT_EQ(to_sender, 4000U);    // a node not attached: everyone hears it
  EXPECT_EQ(rig.channel.counters().babbled, 4000U);
}

TEST(BusFaultChannel, TakesOnlyItsOwnBusAndSaysWhenItIsDown) {
  faults::FaultTimeline tl;
  tl.faults.push_back(bus_fault(UnitKind::kControlBus, FaultKind::kInterfaceDown, 5.0, 5.0));
  tl.faults.push_back(bus_fault(UnitKind::kSensorBus, FaultKind::kFrameLoss, 0.0, 100.0));
  tl.faults[1].bus.percent = 100.0;
  const BusFaultChannel control(tl, UnitKind::kControlBus, 1U);
  EXPECT_FALSE(control.down_at(4.9));
  EXPECT_TRUE(control.down_at(5.0));
  EXPECT_FALSE(control.down_at(10.0));
  Rig control_rig(tl, UnitKind::kControlBus);  // the sensor bus's loss is not its own
  control_rig.send(1U, 0);
  EXPECT_EQ(control_rig.received().size(), 1U);
  Rig sensor_rig(tl, UnitKind::kSensorBus);
  sensor_rig.send(1U, 0);
  EXPECT_TRUE(sensor_rig.received().empty());
  EXPECT_FALSE(sensor_rig.channel.down_at(6.0));
}

// bus_off: dpfw's port on that bus is error passive for passive_s, then bus-off to the end;
// a bus-off node of a memory bus neither sends nor receives (ISO 11898-1).
TEST(BusFaultChannel, ABusOffIsErrorPassiveThenBusOffAndCutsThatNodeOff) {
  faults::FaultTimeline tl;
  tl.faults.push_back(bus_fault(UnitKind::kControlBus, FaultKind::kBusOff, 5.0, 5.0));
  tl.faults[0].bus.passive_s = 0.2;
  const BusFaultChannel control(tl, UnitKind::kControlBus, 1U);
  EXPECT_EQ(control.port_state_at(4.9, 0U), hal::CanBusState::kActive);
  EXPECT_EQ(control.port_state_at(5.1, 0U), hal::CanBusState::kErrorPassive);
  EXPECT_EQ(control.port_state_at(5.2, 0U), hal::CanBusState::kBusOff);
  EXPECT_EQ(control.port_state_at(9.9, 0U), hal::CanBusState::kBusOff);
  EXPECT_EQ(control.port_state_at(10.0, 0U), hal::CanBusState::kActive);
  EXPECT_FALSE(control.down_at(6.0));                                    // not the medium's
  EXPECT_EQ(control.port_state_at(6.0, 1U), hal::CanBusState::kActive);  // A's, not B's
  const BusFaultChannel sensor(tl, UnitKind::kSensorBus, 1U);
  EXPECT_EQ(sensor.port_state_at(6.0, 0U), hal::CanBusState::kActive);

  Rig rig(tl, UnitKind::kControlBus);
  rig.receiver.set_state(hal::CanBusState::kErrorPassive);
  rig.send(1U, 0);
  EXPECT_EQ(rig.received().size(), 1U);  // error passive still takes part
  rig.receiver.set_state(hal::CanBusState::kBusOff);
  rig.send(2U, kMs);
  EXPECT_TRUE(rig.received().empty());
  rig.sender.set_state(hal::CanBusState::kBusOff);
  rig.receiver.set_state(hal::CanBusState::kActive);
  rig.send(3U, 2 * kMs);
  EXPECT_TRUE(rig.received().empty());
  EXPECT_EQ(rig.sender.stats().tx_io_errors.value(), 1U);
}

// A split (control_bus_split): each node hears its own side; the drives node's frames are on
// their drive's side, and a command reaches it only from its drive's side.
TEST(BusFaultChannel, ASplitKeepsEachSidesFramesOnItsSide) {
  const faults::FaultTimeline none;
  BusFaultChannel channel(none, UnitKind::kControlBus, 7U);
  hal::MemoryBusSegment<4, 64> seg;
  using Node = hal::MemoryBusSegment<4, 64>::Node;
  Node a, drives, b, tap;  // attach order 0..3
  for (Node* n : {&a, &drives, &b, &tap}) ASSERT_EQ(seg.attach(*n), Status::kOk);
  seg.set_channel(&channel);
  BusFaultChannel::Split split;
  split.on = true;
  split.node_side = {0U, 0U, 1U, BusFaultChannel::kTap};
  split.drives_node = 1U;
  split.far_drives = 0b100U;  // drive 2 with b
  channel.set_split(split);
  auto frame = [](std::uint32_t id) {
    hal::CanFrame f{};
    f.id = id;
    f.dlc = 1;
    return f;
  };
  auto count = [](Node& n) {
    std::size_t c = 0;
    hal::CanRxFrame r{};
    while (n.receive(r) == Status::kOk) ++c;
    return c;
  };
  // a commands drives 0 and 2, b commands drive 2 (and its authenticator).
  ASSERT_EQ(a.send(frame(protocol::kIdThrusterCommandBase + 0U), kMs), Status::kOk);
  ASSERT_EQ(a.send(frame(protocol::kIdThrusterCommandBase + 2U), kMs), Status::kOk);
  ASSERT_EQ(b.send(frame(protocol::kIdThrusterCommandBase + 2U), kMs), Status::kOk);
  ASSERT_EQ(b.send(frame(protocol::kIdThrusterCommandBase + 2U + protocol::kIdAuthOffset), kMs),
            Status::kOk);
  seg.deliver(0);
  EXPECT_EQ(count(drives), 3U);  // a's command 0, b's command 2 and its authenticator
  EXPECT_EQ(count(b), 0U);       // a's frames stay on a's side
  EXPECT_EQ(count(a), 0U);       // b's too
  EXPECT_EQ(count(tap), 4U);
  // The drives' feedback: drive 0's to a, drive 2's to b.
  ASSERT_EQ(drives.send(frame(protocol::kIdThrusterFeedbackBase + 0U), kMs), Status::kOk);
  ASSERT_EQ(drives.send(frame(protocol::kIdThrusterFeedbackBase + 2U), kMs), Status::kOk);
  seg.deliver(0);
  EXPECT_EQ(count(a), 1U);
  EXPECT_EQ(count(b), 1U);
  // Kept: a's two from b, a's command 2 from the drives, b's two from a, each feedback from the
  // other side's controller.
  EXPECT_EQ(channel.split_blocked(), 7U);
  // Healed: everything reaches everyone again.
  channel.set_split(BusFaultChannel::Split{});
  ASSERT_EQ(a.send(frame(protocol::kIdThrusterCommandBase + 2U), kMs), Status::kOk);
  seg.deliver(0);
  EXPECT_EQ(count(drives), 1U);
  EXPECT_EQ(count(b), 1U);
}

}  // namespace
}  // namespace dp::sil
