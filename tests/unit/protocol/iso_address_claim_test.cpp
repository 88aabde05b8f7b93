// ISO 11783-5 address claim and request (issue 14): the NAME's field layout, its text form, and
// the frames, checked against the DBC's IsoAddressClaim layout through the signal codec.
#include "firmware/protocol/iso_address_claim.hpp"

#include <gtest/gtest.h>

#include "firmware/protocol/signal_codec.hpp"

namespace dp::protocol {
namespace {

// A NAME as a device list prints it (the boattools README's example device: unique number
// 123456, manufacturer 229 Garmin, Navigation / Ownship Position (GNSS), self-addressing).
constexpr IsoName kGarminGps = 0xC27891051CA1E240ULL;

TEST(IsoName, FieldsOfAPrintedName) {
  const IsoNameFields f = unpack_iso_name(kGarminGps);
  EXPECT_EQ(f.unique_number, 123456U);
  EXPECT_EQ(f.manufacturer_code, 229U);
  EXPECT_EQ(f.device_function, 145U);
  EXPECT_EQ(f.device_class, 60U);
  EXPECT_EQ(f.industry_group, 4U);
  EXPECT_TRUE(f.arbitrary_address_capable);
  EXPECT_EQ(pack_iso_name(f), kGarminGps);
}

TEST(IsoName, PackCutsEachFieldToItsBits) {
  IsoNameFields f{};
  f.unique_number = 0xFFFFFFFFU;  // 21 bits used
  f.device_class = 0xFFU;         // 7 bits
  const IsoName n = pack_iso_name(f);
  EXPECT_EQ(n & 0x1FFFFFU, 0x1FFFFFU);
  EXPECT_EQ((n >> 21U) & 0x7FFU, 0U) << "the unique number spilled into the manufacturer";
  EXPECT_EQ((n >> 48U) & 1U, 0U) << "the class spilled into the spare bit";
  EXPECT_EQ(unpack_iso_name(n).device_class, 127U);
}

TEST(IsoName, TextIsHexWithSixteenDigits) {
  IsoName n = 0U;
  ASSERT_TRUE(parse_iso_name("0xC27891051CA1E240", n));
  EXPECT_EQ(n, kGarminGps);
  ASSERT_TRUE(parse_iso_name("0Xc27891051ca1e240", n));
  EXPECT_EQ(n, kGarminGps);
  std::array<char, kIsoNameTextSize> text{};
  format_iso_name(kGarminGps, text);
  EXPECT_STREQ(text.data(), "0xC27891051CA1E240");
  for (const char* bad : {"", "0x", "C27891051CA1E240", "0xC27891051CA1E24", "0xC27891051CA1E2400",
                          "0xC27891051CA1E24G", " 0xC27891051CA1E240"}) {
    EXPECT_FALSE(parse_iso_name(bad, n)) << "'" << bad << "'";
  }
  EXPECT_FALSE(parse_iso_name(nullptr, n));
}

TEST(IsoAddressClaim, FrameMatchesTheDbcLayout) {
  hal::CanFrame f{};
  ASSERT_EQ(encode_address_claim(kGarminGps, 35U, f), Status::kOk);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.dlc, 8U);
  const Nmea2000Id id = parse_nmea2000_id(f.id);
  EXPECT_EQ(id.pgn, kPgnIsoAddressClaim);
  EXPECT_EQ(id.source, 35U);
  EXPECT_EQ(id.destination, kGlobalAddress);
  EXPECT_EQ(id.priority, kIsoNetworkPriority);
  // The DBC's signals read the same fields from the frame.
  const MessageSpec* m = match_frame(f.id, true);
  ASSERT_NE(m, nullptr);
  EXPECT_STREQ(m->name, "IsoAddressClaim");
  EXPECT_EQ(m->id & 0x03FFFF00U, f.id & 0x03FFFF00U) << "priority aside, the table's identifier";
  const IsoNameFields x = unpack_iso_name(kGarminGps);
  auto field = [&](const char* name) {
    const SignalSpec* s = m->signal(name);
    EXPECT_NE(s, nullptr) << name;
    const DecodedSignal v = decode(*s, f.data);
    EXPECT_EQ(v.state, SignalState::kValid) << name;
    return v.value;
  };
  EXPECT_EQ(field("UniqueNumber"), x.unique_number);
  EXPECT_EQ(field("ManufacturerCode"), x.manufacturer_code);
  EXPECT_EQ(field("DeviceInstanceLower"), x.device_instance_lower);
  EXPECT_EQ(field("DeviceInstanceUpper"), x.device_instance_upper);
  EXPECT_EQ(field("DeviceFunction"), x.device_function);
  EXPECT_EQ(field("DeviceClass"), x.device_class);
  EXPECT_EQ(field("SystemInstance"), x.system_instance);
  EXPECT_EQ(field("IndustryGroup"), x.industry_group);
  EXPECT_EQ(field("ArbitraryAddressCapable"), 1.0);

  AddressClaim c{};
  ASSERT_EQ(decode_address_claim(f, c), Status::kOk);
  EXPECT_EQ(c.name, kGarminGps);
  EXPECT_EQ(c.source, 35U);
  hal::CanFrame shorter = f;
  shorter.dlc = 7U;
  EXPECT_EQ(decode_address_claim(shorter, c), Status::kInvalidArgument);
  hal::CanFrame other = f;
  other.id = make_nmea2000_id(6U, kPgnPositionRapid, 35U);
  EXPECT_EQ(decode_address_claim(other, c), Status::kInvalidArgument);
}

TEST(IsoRequest, ForTheClaimFromTheNullAddressToEveryDevice) {
  hal::CanFrame f{};
  ASSERT_EQ(encode_iso_request(kPgnIsoAddressClaim, kNullAddress, kGlobalAddress, f), Status::kOk);
  EXPECT_EQ(f.dlc, 3U);
  const MessageSpec* m = match_frame(f.id, true);
  ASSERT_NE(m, nullptr);
  EXPECT_STREQ(m->name, "IsoRequest");
  EXPECT_EQ(m->id, f.id & ~0xFFU) << "the DBC's identifier: priority 6, to 255, source aside";
  EXPECT_EQ(decode(*m->signal("RequestedPgn"), f.data).value, 60928.0);
  IsoRequest q{};
  ASSERT_EQ(decode_iso_request(f, q), Status::kOk);
  EXPECT_EQ(q.pgn, kPgnIsoAddressClaim);
  EXPECT_EQ(q.source, kNullAddress);
  EXPECT_EQ(q.destination, kGlobalAddress);
  // Addressed to one device; padded to 8 bytes (some devices do): still a request.
  ASSERT_EQ(encode_iso_request(kPgnIsoAddressClaim, kNullAddress, 35U, f), Status::kOk);
  f.dlc = 8U;
  ASSERT_EQ(decode_iso_request(f, q), Status::kOk);
  EXPECT_EQ(q.destination, 35U);
  f.dlc = 2U;
  EXPECT_EQ(decode_iso_request(f, q), Status::kInvalidArgument);
  EXPECT_EQ(encode_iso_request(0x40000U, kNullAddress, kGlobalAddress, f),
            Status::kInvalidArgument);
}

}  // namespace
}  // namespace dp::protocol
