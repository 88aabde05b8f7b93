#include "firmware/estimation/reference_set.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using dp::Status;
using dp::TimeNs;
using dp::Vector2;
using dp::estimation::HeadingReferences;
using dp::estimation::kMaxReferences;
using dp::estimation::PositionReferences;
using dp::estimation::ReferenceConfig;
using dp::estimation::ReferenceSample;
using dp::estimation::ReferenceState;

std::array<ReferenceSample, kMaxReferences> samples(TimeNs t, const Vector2& a, const Vector2& b,
                                                    const Vector2& c) {
  std::array<ReferenceSample, kMaxReferences> s{};
  const std::array<Vector2, 3> v{a, b, c};
  for (std::size_t k = 0; k < 3; ++k) {
    s[k] = ReferenceSample{true, t, v[k], v[k] + Vector2::Constant(static_cast<double>(t))};
  }
  return s;
}

TEST(ReferenceSet, MedianVotingRejectsTheOneThatLies) {
  PositionReferences refs;
  std::array<ReferenceConfig, kMaxReferences> cfg{};
  cfg[0].jump_gate = cfg[1].jump_gate = cfg[2].jump_gate = 100.0;  // only voting acts
  ASSERT_EQ(refs.init(3, cfg), Status::kOk);
  Vector2 fused;
  double var = 0.0;
  ASSERT_TRUE(refs.update(1, samples(1, {0.1, 0.0}, {-0.1, 0.05}, {4.0, 0.0}), {0, 0}, fused, var));
  EXPECT_EQ(refs.state(2), ReferenceState::kVotedOut);
  EXPECT_TRUE(refs.alarm(2));
  EXPECT_EQ(refs.state(0), ReferenceState::kAccepted);
  EXPECT_NEAR(fused.x(), 0.0, 1e-3);  // weighted mean of the two that agree
  EXPECT_EQ(refs.counters().vote_rejects.value(), 1U);
}

// Issue 14: a sender that states less accuracy (a GNSS's HDOP over the nominal) weighs
// 1 / (sigma s)^2; the information ratio says how much of the nominal the fix carries; a scale
// below 1 or not finite counts as 1 (no sender raises its own weight).
TEST(ReferenceSet, AStatedAccuracyScalesTheWeightAndTheInformation) {
  PositionReferences refs;
  std::array<ReferenceConfig, kMaxReferences> cfg{};
  for (ReferenceConfig& c : cfg) {
    c.jump_gate = 100.0;
    c.vote_gate = 100.0;
    c.variance_gain = 1e-9;  // the deviation term out of the way: the stated sigma alone
  }
  ASSERT_EQ(refs.init(3, cfg), Status::kOk);
  Vector2 fused;
  double var = 0.0;
  auto s = samples(1, {0.0, 0.0}, {0.0, 0.0}, {1.0, 0.0});
  s[2].sigma_scale = 4.0;
  ASSERT_TRUE(refs.update(1, s, {0, 0}, fused, var));
  EXPECT_NEAR(refs.weight(2) / refs.weight(0), 1.0 / 16.0, 1e-6);
  EXPECT_NEAR(fused.x(), (1.0 / 16.0) / (2.0 + 1.0 / 16.0), 1e-6);
  EXPECT_NEAR(refs.information_ratio(), (2.0 + 1.0 / 16.0) / 3.0, 1e-9);
  // Only the poor one fresh: the fix carries a sixteenth.
  s = samples(2, {0.0, 0.0}, {0.0, 0.0}, {1.0, 0.0});
  s[0].fresh = s[1].fresh = false;
  s[2].sigma_scale = 4.0;
  ASSERT_TRUE(refs.update(2, s, {0, 0}, fused, var));
  EXPECT_NEAR(refs.information_ratio(), 1.0 / 16.0, 1e-12);
  for (const double no_raise : {0.5, std::nan(""), -2.0}) {
    s = samples(3, {0.0, 0.0}, {0.0, 0.0}, {1.0, 0.0});
    s[2].sigma_scale = no_raise;
    ASSERT_TRUE(refs.update(3, s, {0, 0}, fused, var));
    EXPECT_NEAR(refs.weight(2) / refs.weight(0), 1.0, 1e-6) << no_raise;
    EXPECT_EQ(refs.information_ratio(), 1.0) << no_raise;
  }
}

TEST(ReferenceSet, HeadingVotingWrapsAroundNorth) {
  HeadingReferences refs;
  std::array<ReferenceConfig, kMaxReferences> cfg{};
  for (auto& c : cfg) {
    c.sigma = 0.002;
    c.vote_gate = 0.02;
    c.jump_gate = 0.1;
    c.range = 7.0;
  }
  ASSERT_EQ(refs.init(3, cfg), Status::kOk);
  Vector2 fused;
  double var = 0.0;
  const double pi = dp::kPi;
  ASSERT_TRUE(refs.update(1, samples(1, {pi - 0.001, 0}, {-pi + 0.001, 0}, {pi - 0.2, 0}), {pi, 0},
                          fused, var));
  EXPECT_EQ(refs.state(2), ReferenceState::kJump);
  EXPECT_NEAR(std::fabs(fused.x()), pi, 1e-6);  // averaged across +-pi, not to 0
}

TEST(ReferenceSet, RangeAndInitChecks) {
  PositionReferences refs;
  std::array<ReferenceConfig, kMaxReferences> cfg{};
  EXPECT_EQ(refs.init(0, cfg), Status::kInvalidArgument);
  cfg[0].frozen_samples = 1;
  EXPECT_EQ(refs.init(1, cfg), Status::kInvalidArgument);
  cfg[0].frozen_samples = 10;
  ASSERT_EQ(refs.init(1, cfg), Status::kOk);
  Vector2 fused;
  double var = 0.0;
  auto s = samples(1, {6000.0, 0.0}, {0, 0}, {0, 0});
  EXPECT_FALSE(refs.update(1, s, {6000.0, 0.0}, fused, var));
  EXPECT_EQ(refs.state(0), ReferenceState::kRange);
  s[0].value = Vector2{std::nan(""), 0.0};
  EXPECT_FALSE(refs.update(2, s, {0.0, 0.0}, fused, var));
  EXPECT_EQ(refs.counters().range_rejects.value(), 2U);
}

// Re-acquisition is time-based: a 1 Hz reference (fresh every 10th period) that fails only the
// jump test (the prediction drifted, e.g. after dead reckoning) is accepted again once nothing has
// been accepted for reacquire_s, and the periods without fresh samples do not restart the wait.
TEST(ReferenceSet, ReacquiresSlowReferenceAfterReacquireTime) {
  PositionReferences refs;
  std::array<ReferenceConfig, kMaxReferences> cfg{};
  cfg[0].reacquire_s = 2.0;
  cfg[0].timeout_s = 5.0;
  ASSERT_EQ(refs.init(1, cfg), Status::kOk);
  Vector2 fused;
  double var = 0.0;
  const TimeNs period = 100'000'000;  // 0.1 s
  int first_accepted = -1;
  for (int k = 0; k <= 30; ++k) {
    const TimeNs t = k * period;
    std::array<ReferenceSample, kMaxReferences> s{};
    s[0].fresh = (k % 10) == 0;
    s[0].stamp_ns = t;
    s[0].value = Vector2{10.0, 0.0};  // 10 m from the prediction: fails the 3 m jump gate
    s[0].raw = Vector2{static_cast<double>(k), 0.0};
    if (refs.update(t, s, Vector2::Zero(), fused, var) && first_accepted < 0) {
      first_accepted = k;
    }
  }
  EXPECT_EQ(first_accepted, 20);  // the fix at 2 s: jump-only since the fix at 0 s
  EXPECT_EQ(refs.counters().reacquired.value(), 1U);
}

// Step 7: two usable references cannot be voted. Two GNSS with 0.5 m white noise (the packages'
// sigma) at 10 Hz for 10 min agree; then one drifts at 5 cm/s and the pair disagrees once its
// low-passed difference passes the 1.5 m gate; both stay in the fusion; back in agreement the
// alarm clears, and the episode was counted once.
TEST(ReferenceSet, TwoReferencesThatDisagreeAreFlaggedOnce) {
  PositionReferences refs;
  std::array<ReferenceConfig, kMaxReferences> cfg{};
  for (auto& c : cfg) {
    c.jump_gate = 1e3;  // the observer follows the fused mean: a slow drift passes it
    c.frozen_samples = 1000;
  }
  ASSERT_EQ(refs.init(2, cfg), Status::kOk);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.5);
  Vector2 fused;
  double var = 0.0;
  const TimeNs period = 100'000'000;
  auto step = [&](int k, double offset_m) {
    const TimeNs t = k * period;
    std::array<ReferenceSample, kMaxReferences> s{};
    const Vector2 a{noise(rng), noise(rng)};
    const Vector2 b{offset_m + noise(rng), noise(rng)};
    s[0] = ReferenceSample{true, t, a, a};
    s[1] = ReferenceSample{true, t, b, b};
    EXPECT_TRUE(refs.update(t, s, Vector2::Zero(), fused, var));
  };
  double max_quiet = 0.0;
  int k = 0;
  for (; k < 6000; ++k) {
    step(k, 0.0);
    ASSERT_FALSE(refs.disagree()) << "noise alone at " << k;
    max_quiet = std::max(max_quiet, refs.pair_difference());
  }
  EXPECT_LT(max_quiet, 0.5);
  int raised_at = -1;
  for (int d = 0; d < 1200; ++d, ++k) {  // 5 cm/s for 120 s
    step(k, 0.005 * d);
    if (raised_at < 0 && refs.disagree()) {
      raised_at = d;
    }
    EXPECT_EQ(refs.state(0), ReferenceState::kAccepted);
    EXPECT_EQ(refs.state(1), ReferenceState::kAccepted);
  }
  // The low-passed difference lags the ramp by about its time constant (0.5 m): 1.5 m of
  // difference at about 40 s of drift.
  ASSERT_GE(raised_at, 0);
  EXPECT_NEAR(raised_at * 0.1, 40.0, 5.0);
  for (int d = 0; d < 1200; ++d, ++k) {
    step(k, 0.0);
  }
  EXPECT_FALSE(refs.disagree());
  EXPECT_EQ(refs.counters().disagreements.value(), 1U);
}

// With three the vote decides (no disagreement); the two left after one is lost are compared.
TEST(ReferenceSet, ThreeAreVotedTwoLeftAreCompared) {
  PositionReferences refs;
  std::array<ReferenceConfig, kMaxReferences> cfg{};
  for (auto& c : cfg) {
    c.jump_gate = 1e3;
    c.frozen_samples = 1000;
    c.disagree_time_constant_s = 1.0;
  }
  ASSERT_EQ(refs.init(3, cfg), Status::kOk);
  Vector2 fused;
  double var = 0.0;
  const TimeNs period = 100'000'000;
  for (int k = 0; k < 100; ++k) {
    const TimeNs t = k * period;
    const double j = 1e-6 * k;  // changing raw values: not frozen
    auto s = samples(t, {j, 0.0}, {j, 0.0}, {5.0 + j, 0.0});
    ASSERT_TRUE(refs.update(t, s, Vector2::Zero(), fused, var));
    EXPECT_EQ(refs.state(2), ReferenceState::kVotedOut);
    EXPECT_FALSE(refs.disagree());  // the two usable ones agree
  }
  // Reference 1 lost (timeout 2 s): 0 and 2 are the usable pair, 5 m apart.
  for (int k = 100; k < 200; ++k) {
    const TimeNs t = k * period;
    const double j = 1e-6 * k;
    auto s = samples(t, {j, 0.0}, {j, 0.0}, {5.0 + j, 0.0});
    s[1].fresh = false;
    ASSERT_TRUE(refs.update(t, s, Vector2::Zero(), fused, var));
  }
  EXPECT_EQ(refs.state(1), ReferenceState::kTimeout);
  EXPECT_TRUE(refs.disagree());
  EXPECT_EQ(refs.counters().disagreements.value(), 1U);
  cfg[0].disagree_time_constant_s = 0.0;
  EXPECT_EQ(refs.init(3, cfg), Status::kInvalidArgument);
}

}  // namespace
