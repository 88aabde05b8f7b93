#include "hal/base/event_counter.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace {

TEST(EventCounter, CountsUp) {
  dp::EventCounter c;
  EXPECT_EQ(c.value(), 0U);
  c.increment();
  c.add(41U);
  EXPECT_EQ(c.value(), 42U);
}

TEST(EventCounter, SaturatesInsteadOfWrapping) {
  constexpr auto kMax = std::numeric_limits<std::uint32_t>::max();
  dp::EventCounter c;
  c.add(kMax - 1U);
  c.increment();
  EXPECT_EQ(c.value(), kMax);
  c.increment();
  EXPECT_EQ(c.value(), kMax);
  c.add(1000U);
  EXPECT_EQ(c.value(), kMax);
}

}  // namespace
