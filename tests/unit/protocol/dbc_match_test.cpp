// The committed DBC is the source of truth for frame layouts; the firmware's codec table must
// match it message for message and signal for signal, so the two cannot drift apart.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "firmware/protocol/message_spec.hpp"
#include "tests/support/dbc_parser.hpp"

namespace {

using dp::protocol::all_messages;
using dp::protocol::ByteOrder;
using dp::test::DbcMessage;

std::vector<DbcMessage> load() {
  std::vector<DbcMessage> msgs;
  std::string error;
  EXPECT_TRUE(dp::test::parse_dbc_file(DP_DBC_PATH, msgs, error)) << error;
  return msgs;
}

bool close(double a, double b) {
  return std::fabs(a - b) <= 1e-12 * std::max(1.0, std::fabs(b));
}

TEST(DbcMatch, EveryTableMessageIsInTheDbcWithTheSameLayout) {
  const auto dbc = load();
  ASSERT_FALSE(dbc.empty());
  std::map<std::string, const DbcMessage*> by_name;
  for (const auto& m : dbc) {
    by_name[m.name] = &m;
  }
  for (const auto& m : all_messages()) {
    SCOPED_TRACE(m.name);
    auto it = by_name.find(m.name);
    ASSERT_NE(it, by_name.end()) << "message missing from the DBC";
    const DbcMessage& d = *it->second;
    EXPECT_EQ(d.id, m.id);
    EXPECT_EQ(d.extended, m.extended);
    EXPECT_EQ(d.dlc, m.dlc);
    EXPECT_EQ(d.cycle_time_ms, m.cycle_time_ms) << "GenMsgCycleTime";
    ASSERT_EQ(d.signals.size(), m.signals.size());
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
      const auto& s = m.signals[i];
      const auto& ds = d.signals[i];
      SCOPED_TRACE(s.name);
      EXPECT_EQ(ds.name, s.name);
      EXPECT_EQ(ds.start_bit, s.start_bit);
      EXPECT_EQ(ds.length, s.length);
      EXPECT_EQ(ds.little_endian, s.byte_order == ByteOrder::kLittleEndian);
      EXPECT_EQ(ds.is_signed, s.is_signed);
      EXPECT_TRUE(close(ds.factor, s.factor)) << ds.factor << " vs " << s.factor;
      EXPECT_TRUE(close(ds.offset, s.offset));
      EXPECT_TRUE(close(ds.minimum, s.minimum)) << ds.minimum << " vs " << s.minimum;
      EXPECT_TRUE(close(ds.maximum, s.maximum)) << ds.maximum << " vs " << s.maximum;
      EXPECT_EQ(ds.unit, s.unit);
    }
  }
}

TEST(DbcMatch, EveryDbcMessageIsInTheTable) {
  for (const auto& d : load()) {
    EXPECT_NE(dp::protocol::find_message(d.name.c_str()), nullptr) << d.name << " only in the DBC";
  }
}

TEST(DbcMatch, SignalsDoNotOverlapAndFitTheFrame) {
  for (const auto& m : all_messages()) {
    std::uint64_t used = 0;
    for (const auto& s : m.signals) {
      ASSERT_EQ(s.byte_order, ByteOrder::kLittleEndian) << "layouts here are little-endian";
      ASSERT_LE(s.start_bit + s.length, 8U * m.dlc) << m.name << "." << s.name;
      const std::uint64_t mask = (s.length == 64 ? ~0ULL : ((1ULL << s.length) - 1ULL))
                                 << s.start_bit;
      EXPECT_EQ(used & mask, 0U) << m.name << "." << s.name << " overlaps";
      used |= mask;
    }
  }
}

}  // namespace
