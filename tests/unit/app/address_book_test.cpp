// The address book (issue 14): a sensor bound by its NAME keeps its role when its device claims
// another address; a device of another NAME at its address is refused with a conflict; one
// device, one NAME, one address. And through the decoder: the frames follow the claims.
#include "firmware/app/address_book.hpp"

#include <gtest/gtest.h>

#include "firmware/app/frame_decoder.hpp"
#include "firmware/protocol/iso_address_claim.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace {

using namespace dp::app;
using dp::Status;
using dp::protocol::AddressClaim;
using dp::protocol::IsoName;
using Kind = NameProblem::Kind;

constexpr IsoName kGnss1 = 0xC0789100FFC186A1ULL, kGnss2 = 0xC0789101FFC186A2ULL;
constexpr IsoName kGyro1 = 0xC050A000FFC18705ULL;
constexpr IsoName kStranger = 0x4078910000C00001ULL;  // not arbitrary-address capable: lower

struct Bus {
  SensorSources sources{no_sources()};
  SensorNames names{};
  Bus() {
    sources[kGnssDevice] = {10, 11, kNoSource};
    sources[kGyroDevice] = {20, 21, kNoSource};
    sources[kWindDevice][0] = 40;  // bound by its address only
    names[kGnssDevice] = {kGnss1, kGnss2, 0U};
    names[kGyroDevice] = {kGyro1, 0U, 0U};
  }
};

TEST(AddressBook, ClaimsWhereExpectedChangeNothing) {
  Bus s;
  AddressBook b;
  ASSERT_EQ(b.init(s.sources, s.names), Status::kOk);
  b.on_claim({10, kGnss1});
  b.on_claim({11, kGnss2});
  b.on_claim({20, kGyro1});
  EXPECT_EQ(b.counters().claims.value(), 3U);
  EXPECT_EQ(b.counters().moves.value(), 0U);
  EXPECT_EQ(b.conflicts(), 0U);
  EXPECT_EQ(b.last_move().sequence, 0U);
  EXPECT_EQ(b.unit_of(kGnssDevice, 3, 11), 1);
  EXPECT_EQ(b.unit_of(kWindDevice, 1, 40), 0);
}

TEST(AddressBook, ADeviceThatMovesKeepsItsRole) {
  Bus s;
  AddressBook b;
  ASSERT_EQ(b.init(s.sources, s.names), Status::kOk);
  b.on_claim({110, kGnss2});
  EXPECT_EQ(b.unit_of(kGnssDevice, 3, 110), 1);
  EXPECT_EQ(b.unit_of(kGnssDevice, 3, 11), -1) << "the old address is nobody's now";
  EXPECT_EQ(b.counters().moves.value(), 1U);
  EXPECT_EQ(b.conflicts(), 0U) << "a move is no conflict";
  EXPECT_EQ(b.last_move().sequence, 1U);
  EXPECT_EQ(b.last_move().name, kGnss2);
  EXPECT_EQ(b.last_move().from, 11U);
  EXPECT_EQ(b.last_move().to, 110U);
}

TEST(AddressBook, OneDeviceInTwoRolesMovesInBoth) {
  Bus s;
  s.sources[kGyroDevice][1] = 10;  // a GNSS compass: gnss 1 and gyro 2 are one device
  s.names[kGyroDevice][1] = kGnss1;
  AddressBook b;
  ASSERT_EQ(b.init(s.sources, s.names), Status::kOk);
  b.on_claim({77, kGnss1});
  EXPECT_EQ(b.unit_of(kGnssDevice, 3, 77), 0);
  EXPECT_EQ(b.unit_of(kGyroDevice, 3, 77), 1);
  EXPECT_EQ(b.counters().moves.value(), 1U);
}

TEST(AddressBook, AStrangerAtASensorsAddressIsAConflictUntilTheSensorClaimsAgain) {
  Bus s;
  AddressBook b;
  ASSERT_EQ(b.init(s.sources, s.names), Status::kOk);
  b.on_claim({10, kStranger});
  EXPECT_EQ(b.unit_of(kGnssDevice, 3, 10), -1) << "the stranger's frames are not gnss 1's";
  EXPECT_EQ(b.conflicts(), 1U << sensor_unit_bit(kGnssDevice, 0));
  EXPECT_EQ(b.counters().taken_over.value(), 1U);
  // The sensor lost the arbitration and claims elsewhere: its role back, the conflict over; the
  // event stays for the cycle that has not seen it yet.
  b.on_claim({110, kGnss1});
  EXPECT_EQ(b.unit_of(kGnssDevice, 3, 110), 0);
  EXPECT_EQ(b.conflicts(), 0U);
  EXPECT_EQ(b.take_conflict_events(), 1U << sensor_unit_bit(kGnssDevice, 0));
  EXPECT_EQ(b.take_conflict_events(), 0U);
  EXPECT_EQ(b.last_move().from, kNoSource) << "it had no address when it claimed";
  // A stranger at an address no bound unit has: another device on the bus, nothing more.
  b.on_claim({90, kStranger});
  EXPECT_EQ(b.counters().other_devices.value(), 1U);
  EXPECT_EQ(b.conflicts(), 0U);
  // At the address of a unit bound by address only: it cannot be told from that unit.
  b.on_claim({40, kStranger});
  EXPECT_EQ(b.unit_of(kWindDevice, 1, 40), 0);
  EXPECT_EQ(b.conflicts(), 0U);
}

// Found by the decoder's fuzz target: a bound NAME claiming the address of a unit of the same
// device bound by its address only would leave one address on two units. It gets none instead,
// in conflict; the address-bound unit keeps its package address.
TEST(AddressBook, ABoundDeviceAtAnAddressBoundUnitsAddressIsAConflict) {
  Bus s;
  s.sources[kGnssDevice][2] = 12;  // gnss 3: bound by its address only
  AddressBook b;
  ASSERT_EQ(b.init(s.sources, s.names), Status::kOk);
  b.on_claim({12, kGnss1});
  EXPECT_EQ(b.address(kGnssDevice, 0), kNoSource);
  EXPECT_EQ(b.unit_of(kGnssDevice, 3, 12), 2);
  EXPECT_EQ(b.conflicts(), 1U << sensor_unit_bit(kGnssDevice, 0));
  EXPECT_EQ(b.counters().ambiguous.value(), 1U);
  EXPECT_EQ(b.counters().moves.value(), 0U);
  b.on_claim({13, kGnss1});  // elsewhere: its role back
  EXPECT_EQ(b.unit_of(kGnssDevice, 3, 13), 0);
  EXPECT_EQ(b.conflicts(), 0U);
}

TEST(AddressBook, ADeviceThatCannotClaimIsAConflict) {
  Bus s;
  AddressBook b;
  ASSERT_EQ(b.init(s.sources, s.names), Status::kOk);
  b.on_claim({dp::protocol::kNullAddress, kGyro1});
  EXPECT_EQ(b.unit_of(kGyroDevice, 3, 20), -1);
  EXPECT_EQ(b.conflicts(), 1U << sensor_unit_bit(kGyroDevice, 0));
  EXPECT_EQ(b.counters().cannot_claim.value(), 1U);
  b.on_claim({20, kGyro1});
  EXPECT_EQ(b.conflicts(), 0U);
  EXPECT_EQ(b.unit_of(kGyroDevice, 3, 20), 0);
}

TEST(AddressBook, ABoundDeviceTakingAnothersAddressDisplacesItWithoutConflict) {
  Bus s;
  AddressBook b;
  ASSERT_EQ(b.init(s.sources, s.names), Status::kOk);
  b.on_claim({11, kGnss1});  // gnss 1 won address 11 from gnss 2, which will claim elsewhere
  EXPECT_EQ(b.unit_of(kGnssDevice, 3, 11), 0);
  EXPECT_EQ(b.address(kGnssDevice, 1), kNoSource);
  EXPECT_EQ(b.counters().displaced.value(), 1U);
  EXPECT_EQ(b.conflicts(), 0U);
  b.on_claim({12, kGnss2});
  EXPECT_EQ(b.unit_of(kGnssDevice, 3, 12), 1);
}

TEST(AddressBook, NamesAreCheckedOneDeviceOneNameOneAddress) {
  {
    Bus s;
    EXPECT_EQ(check_sensor_names(s.sources, s.names).kind, Kind::kNone);
  }
  {
    Bus s;
    s.names[kGnssDevice][1] = kGnss1;
    const NameProblem p = check_sensor_names(s.sources, s.names);
    EXPECT_EQ(p.kind, Kind::kNameTwiceInDevice);
    EXPECT_EQ(p.unit_a, 0U);
    EXPECT_EQ(p.unit_b, 1U);
  }
  {
    Bus s;
    s.names[kGyroDevice][1] = kGnss1;  // gnss 1's NAME at address 21
    EXPECT_EQ(check_sensor_names(s.sources, s.names).kind, Kind::kOneNameTwoAddresses);
  }
  {
    Bus s;
    s.sources[kGyroDevice][0] = 10;  // gyro 1 (another NAME) at gnss 1's address
    EXPECT_EQ(check_sensor_names(s.sources, s.names).kind, Kind::kTwoNamesOneAddress);
  }
  {
    Bus s;
    s.names[kGnssDevice][2] = 0xC0789102FFC186A3ULL;  // unit 3 has no address
    EXPECT_EQ(check_sensor_names(s.sources, s.names).kind, Kind::kNameWithoutAddress);
    AddressBook b;
    EXPECT_EQ(b.init(s.sources, s.names), Status::kInvalidArgument);
  }
}

// Through the decoder: a claim frame moves the unit; its frames are taken from the new address
// and refused (unknown_source) from the old one.
TEST(AddressBook, DecoderFollowsTheClaims) {
  Bus s;
  DecoderConfig c;
  c.sources = s.sources;
  c.names = s.names;
  FrameDecoder dec;
  ASSERT_EQ(dec.init(c), Status::kOk);
  Inputs in;
  auto claim = [&](std::uint8_t src, IsoName name) {
    dp::hal::CanRxFrame rx{};
    EXPECT_EQ(dp::protocol::encode_address_claim(name, src, rx.frame), Status::kOk);
    return dec.decode(rx, dp::protocol::Bus::kSensor, in);
  };
  auto position = [&](std::uint8_t src, double lat) {
    const auto* m = dp::protocol::find_message("PositionRapidUpdate");
    dp::hal::CanRxFrame rx{};
    rx.frame.id = dp::protocol::make_nmea2000_id(2, dp::protocol::kPgnPositionRapid, src);
    rx.frame.extended = true;
    rx.frame.dlc = 8;
    EXPECT_EQ(dp::protocol::encode(*m->signal("Latitude"), lat, rx.frame.data), Status::kOk);
    EXPECT_EQ(dp::protocol::encode(*m->signal("Longitude"), 2.5, rx.frame.data), Status::kOk);
    return dec.decode(rx, dp::protocol::Bus::kSensor, in);
  };
  ASSERT_EQ(claim(111, kGnss2), Status::kOk);
  EXPECT_EQ(position(111, 60.0001), Status::kOk);
  EXPECT_NEAR(in.position[1].value.latitude_deg, 60.0001, 1e-7);
  EXPECT_EQ(position(11, 61.0), Status::kInvalidArgument);
  EXPECT_EQ(dec.counters().unknown_source.value(), 1U);
  ASSERT_EQ(claim(10, kStranger), Status::kOk);
  EXPECT_EQ(position(10, 61.0), Status::kInvalidArgument);
  EXPECT_EQ(in.position[0].ever(), false) << "the stranger's fix is not gnss 1's";
  EXPECT_EQ(dec.take_address_conflicts(), 1U << sensor_unit_bit(kGnssDevice, 0));
  EXPECT_EQ(dec.address_book().counters().claims.value(), 2U);
  // A claim with the wrong length is refused and counted, the book untouched.
  dp::hal::CanRxFrame bad{};
  ASSERT_EQ(dp::protocol::encode_address_claim(kGnss1, 50, bad.frame), Status::kOk);
  bad.frame.dlc = 6;
  EXPECT_EQ(dec.decode(bad, dp::protocol::Bus::kSensor, in), Status::kInvalidArgument);
  EXPECT_EQ(dec.address_book().counters().claims.value(), 2U);
}

}  // namespace
