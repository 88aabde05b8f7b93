// Up to three redundant references of one quantity (horizontal position, or heading), checked and
// fused every control period. Per reference, in this order:
//   1. timeout   : no fresh sample for timeout_s -> lost (alarm, counted once per loss)
//   2. quality   : the sender says the sample is not good enough (ReferenceSample::quality_ok:
//                  a GNSS fix whose method or HDOP the package does not accept, Estimator)
//                  -> rejected, counted once per episode
//   2a. range    : |value| > range (position: distance from the local origin; heading: |angle|)
//                  or non-finite -> rejected
//   3. frozen    : frozen_samples identical consecutive raw samples -> frozen until it changes
//   4. jump      : |value - predicted| > jump_gate (prediction test against the observer)
//   5. voting    : with three candidates, one farther than vote_gate from the component-wise
//                  median is rejected (the median of three tolerates one liar)
//   6. weighting : accepted values fused with weights 1 / ((sigma s_k)^2 + v_k), s_k >= 1 the
//                  sender's stated accuracy against the nominal (ReferenceSample::sigma_scale: a
//                  GNSS's HDOP), v_k an exponentially weighted estimate of the reference's
//                  squared deviation from the median (three candidates) or from the prediction
//                  (fewer), so a drifting or noisy reference loses weight before it is voted out.
//   7. pair      : with exactly two usable references (none of three voting, or one of three
//                  out) the vote cannot tell which one is wrong; their difference (the latest
//                  accepted values) is low-passed with disagree_time_constant_s, and above the
//                  larger of their vote gates the pair disagrees (disagree(); counted once per
//                  episode; clear again below half the gate). Both stay in the fusion: the
//                  operator deselects one (issue 13, two-reference disagreement).
// Every rejection increments a counter and sets the reference's alarm flag. Re-acquisition:
// when no reference has been accepted for reacquire_s while at least one keeps failing only the
// jump test (e.g. after dead reckoning, when the prediction has drifted), the next fresh samples
// that fail only the jump test are accepted again (voted among themselves when three; counted).
// The time runs across periods without fresh samples, so a 1 Hz reference re-acquires as fast
// as a 10 Hz one.
// Heading (Angular = true) uses component 0 only, with differences wrapped to [-pi, pi).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/estimation/types.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::estimation {

inline constexpr std::size_t kMaxReferences = 3;

struct ReferenceConfig {
  double sigma{0.5};                 ///< nominal 1-sigma (m or rad), > 0
  double timeout_s{2.0};             ///< > 0
  double range{5000.0};              ///< > 0
  std::uint32_t frozen_samples{10};  ///< >= 2
  double jump_gate{3.0};             ///< > 0
  double vote_gate{1.5};             ///< > 0
  double variance_gain{0.02};        ///< in (0, 1]
  double reacquire_s{2.0};           ///< > 0
  /// Time constant of the low-passed difference of a pair (step 7), > 0. The larger of the
  /// pair's two values applies.
  double disagree_time_constant_s{10.0};
};

struct ReferenceSample {
  bool fresh{false};  ///< a new sample arrived this period
  TimeNs stamp_ns{0};
  Vector2 value{
      Vector2::Zero()};          ///< converted value (position: CO north/east m; heading: [psi, 0])
  Vector2 raw{Vector2::Zero()};  ///< as received (lat/lon or heading), for the frozen test
  bool quality_ok{true};         ///< false: the sender's own quality rules it out (step 2)
  /// The sender's own accuracy against the nominal one (step 6): the weight takes sigma x this
  /// (a GNSS's stated HDOP over the package's nominal HDOP). Values below 1 or not finite
  /// count as 1: a sender may lower its weight, never raise it above the nominal.
  double sigma_scale{1.0};
};

enum class ReferenceState : std::uint8_t {
  kAccepted,
  kNoData,  ///< no fresh sample this period (not yet timed out)
  kTimeout,
  kRange,
  kFrozen,
  kJump,
  kVotedOut,
  kQuality,  ///< the sender's quality statement rules the sample out (step 2)
};

struct ReferenceCounters {
  EventCounter timeouts;
  EventCounter range_rejects;
  EventCounter quality_rejects;  ///< episodes of a reference ruled out by its quality (step 2)
  EventCounter frozen;
  EventCounter jump_rejects;
  EventCounter vote_rejects;
  EventCounter reacquired;
  EventCounter disagreements;  ///< episodes of two usable references disagreeing (step 7)
};

template <bool Angular>
class ReferenceSet {
 public:
  /// Validates and stores the configs of `count` references (1..3); resets state. O(1).
  [[nodiscard]] Status init(std::size_t count,
                            const std::array<ReferenceConfig, kMaxReferences>& cfg) noexcept;

  /// Checks and fuses this period's samples against the predicted value. Returns true and
  /// writes `fused` (and its variance) when at least one reference was accepted. O(1)
  /// (at most three references).
  [[nodiscard]] bool update(TimeNs now_ns, const std::array<ReferenceSample, kMaxReferences>& in,
                            const Vector2& predicted, Vector2& fused,
                            double& fused_variance) noexcept;

  /// Re-expresses the held positions in a frame whose origin is at `origin` of this one (a
  /// datum move); the raw values (latitude/longitude) stay. Position references only. O(1).
  void move_origin(const Vector2& origin) noexcept requires(!Angular) {
    for (Vector2& v : last_accepted_) {
      v -= origin;
    }
  }

  [[nodiscard]] ReferenceState state(std::size_t k) const noexcept { return state_[k]; }
  /// Alarm: the reference is not usable (lost, rejected or voted out). Cleared when it is
  /// accepted again (the counters keep the history).
  [[nodiscard]] bool alarm(std::size_t k) const noexcept {
    return state_[k] != ReferenceState::kAccepted && state_[k] != ReferenceState::kNoData;
  }
  [[nodiscard]] double weight(std::size_t k) const noexcept { return weight_[k]; }
  /// Of the last fusion: the information its candidates' senders state (sum of 1 / (sigma
  /// s_k)^2) over what they give at their nominal sigma (s_k = 1), in (0, 1]; 1 when every
  /// sender states its nominal accuracy. Fixes come one receiver at a time when their rates
  /// are not in phase, so the weights alone cannot lower a poor receiver's say: the estimator
  /// scales the observer's position gain with this. O(1).
  [[nodiscard]] double information_ratio() const noexcept { return information_ratio_; }
  /// Two usable references, and their low-passed difference above the gate (step 7).
  [[nodiscard]] bool disagree() const noexcept { return disagree_; }
  /// The low-passed difference of the pair (m or rad); 0 while there is no pair.
  [[nodiscard]] double pair_difference() const noexcept { return pair_diff_.norm(); }
  [[nodiscard]] const ReferenceCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] std::size_t count() const noexcept { return count_; }

 private:
  [[nodiscard]] static Vector2 diff(const Vector2& a, const Vector2& b) noexcept;
  [[nodiscard]] static double dist(const Vector2& a, const Vector2& b) noexcept {
    return diff(a, b).norm();
  }
  void update_pair(TimeNs now_ns) noexcept;

  std::array<ReferenceConfig, kMaxReferences> cfg_{};
  std::array<ReferenceState, kMaxReferences> state_{};
  std::array<TimeNs, kMaxReferences> last_fresh_ns_{};
  std::array<bool, kMaxReferences> seen_{};
  std::array<Vector2, kMaxReferences> last_raw_{};
  std::array<std::uint32_t, kMaxReferences> same_count_{};
  std::array<double, kMaxReferences> variance_{};
  std::array<double, kMaxReferences> weight_{};
  double information_ratio_{1.0};
  TimeNs jump_only_since_ns_{0};  ///< start of the period with no acceptance, jump rejects only
  bool jump_only_{false};
  std::array<Vector2, kMaxReferences> last_accepted_{};  ///< latest accepted value
  std::array<bool, kMaxReferences> has_accepted_{};
  std::size_t pair_a_{kMaxReferences};  ///< the pair being compared (step 7)
  std::size_t pair_b_{kMaxReferences};
  TimeNs pair_ns_{0};  ///< last update of pair_diff_
  Vector2 pair_diff_{Vector2::Zero()};
  bool disagree_{false};
  ReferenceCounters counters_{};
  std::size_t count_{0};
};

extern template class ReferenceSet<false>;
extern template class ReferenceSet<true>;

using PositionReferences = ReferenceSet<false>;
using HeadingReferences = ReferenceSet<true>;

}  // namespace dp::estimation
