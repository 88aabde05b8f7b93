#include "firmware/estimation/reference_set.hpp"

#include <algorithm>
#include <cmath>

namespace dp::estimation {
namespace {

bool valid_config(const ReferenceConfig& c) noexcept {
  const bool finite = std::isfinite(c.sigma) && std::isfinite(c.timeout_s) &&
                      std::isfinite(c.range) && std::isfinite(c.jump_gate) &&
                      std::isfinite(c.vote_gate) && std::isfinite(c.variance_gain) &&
                      std::isfinite(c.reacquire_s) && std::isfinite(c.disagree_time_constant_s);
  return finite && c.sigma > 0.0 && c.timeout_s > 0.0 && c.range > 0.0 && c.frozen_samples >= 2 &&
         c.jump_gate > 0.0 && c.vote_gate > 0.0 && c.variance_gain > 0.0 &&
         c.variance_gain <= 1.0 && c.reacquire_s > 0.0 && c.disagree_time_constant_s > 0.0;
}

double median3(double a, double b, double c) noexcept {
  return std::max(std::min(a, b), std::min(std::max(a, b), c));
}

}  // namespace

template <bool Angular>
Vector2 ReferenceSet<Angular>::diff(const Vector2& a, const Vector2& b) noexcept {
  if constexpr (Angular) {
    return Vector2{wrap_to_pi(a.x() - b.x()), 0.0};
  } else {
    return a - b;
  }
}

template <bool Angular>
Status ReferenceSet<Angular>::init(
    std::size_t count, const std::array<ReferenceConfig, kMaxReferences>& cfg) noexcept {
  if (count == 0 || count > kMaxReferences) {
    return Status::kInvalidArgument;
  }
  for (std::size_t k = 0; k < count; ++k) {
    if (!valid_config(cfg[k])) {
      return Status::kInvalidArgument;
    }
  }
  cfg_ = cfg;
  count_ = count;
  for (std::size_t k = 0; k < kMaxReferences; ++k) {
    state_[k] = ReferenceState::kNoData;
    last_fresh_ns_[k] = 0;
    seen_[k] = false;
    last_raw_[k].setZero();
    same_count_[k] = 0;
    variance_[k] = 0.0;
    weight_[k] = 0.0;
    last_accepted_[k].setZero();
    has_accepted_[k] = false;
  }
  jump_only_ = false;
  jump_only_since_ns_ = 0;
  pair_a_ = kMaxReferences;
  pair_b_ = kMaxReferences;
  pair_ns_ = 0;
  pair_diff_.setZero();
  disagree_ = false;
  return Status::kOk;
}

template <bool Angular>
void ReferenceSet<Angular>::update_pair(TimeNs now_ns) noexcept {
  // The usable references (not lost, not rejected) that have an accepted value.
  std::array<std::size_t, kMaxReferences> usable{};
  std::size_t n = 0;
  for (std::size_t k = 0; k < count_; ++k) {
    if (!alarm(k) && has_accepted_[k]) {
      usable[n++] = k;
    }
  }
  if (n != 2) {
    pair_a_ = kMaxReferences;
    pair_b_ = kMaxReferences;
    pair_diff_.setZero();
    disagree_ = false;
    return;
  }
  const Vector2 d = diff(last_accepted_[usable[0]], last_accepted_[usable[1]]);
  if (usable[0] != pair_a_ || usable[1] != pair_b_) {
    pair_a_ = usable[0];  // a new pair starts from zero: one noisy sample proves nothing
    pair_b_ = usable[1];
    pair_diff_.setZero();
    pair_ns_ = now_ns;
  }
  const ReferenceConfig& a = cfg_[pair_a_];
  const ReferenceConfig& b = cfg_[pair_b_];
  const double tc = std::max(a.disagree_time_constant_s, b.disagree_time_constant_s);
  const double h =
      std::max(0.0, static_cast<double>(now_ns - pair_ns_) / static_cast<double>(kNsPerS));
  pair_ns_ = now_ns;
  pair_diff_ += (h / (tc + h)) * (d - pair_diff_);
  const double gate = std::max(a.vote_gate, b.vote_gate);
  const double m = pair_diff_.norm();
  if (!disagree_ && m > gate) {
    disagree_ = true;
    counters_.disagreements.increment();
  } else if (disagree_ && m < 0.5 * gate) {
    disagree_ = false;
  }
}

template <bool Angular>
bool ReferenceSet<Angular>::update(TimeNs now_ns,
                                   const std::array<ReferenceSample, kMaxReferences>& in,
                                   const Vector2& predicted, Vector2& fused,
                                   double& fused_variance) noexcept {
  std::array<bool, kMaxReferences> candidate{};
  std::size_t n_candidates = 0;
  std::size_t n_jump = 0;
  for (std::size_t k = 0; k < count_; ++k) {
    const ReferenceConfig& c = cfg_[k];
    const ReferenceSample& s = in[k];
    weight_[k] = 0.0;
    const ReferenceState before = state_[k];
    if (!s.fresh) {
      const double silent_s =
          static_cast<double>(now_ns - last_fresh_ns_[k]) / static_cast<double>(kNsPerS);
      if (!seen_[k] || silent_s > c.timeout_s) {
        if (seen_[k] && before != ReferenceState::kTimeout) {
          counters_.timeouts.increment();
        }
        state_[k] = seen_[k] ? ReferenceState::kTimeout : ReferenceState::kNoData;
      } else if (before == ReferenceState::kAccepted) {
        state_[k] = ReferenceState::kNoData;
      }
      continue;
    }
    seen_[k] = true;
    last_fresh_ns_[k] = s.stamp_ns;
    // The sender's quality statement.
    if (!s.quality_ok) {
      if (before != ReferenceState::kQuality) {
        counters_.quality_rejects.increment();
      }
      state_[k] = ReferenceState::kQuality;
      continue;
    }
    // Range (and finiteness).
    const double magnitude = Angular ? std::fabs(s.raw.x()) : s.value.norm();
    if (!s.value.allFinite() || !s.raw.allFinite() || magnitude > c.range) {
      state_[k] = ReferenceState::kRange;
      counters_.range_rejects.increment();
      continue;
    }
    // Frozen value.
    same_count_[k] = (s.raw == last_raw_[k]) ? same_count_[k] + 1 : 1;
    last_raw_[k] = s.raw;
    if (same_count_[k] >= c.frozen_samples) {
      if (before != ReferenceState::kFrozen) {
        counters_.frozen.increment();
      }
      state_[k] = ReferenceState::kFrozen;
      continue;
    }
    // Prediction (jump) test.
    if (dist(s.value, predicted) > c.jump_gate) {
      state_[k] = ReferenceState::kJump;
      counters_.jump_rejects.increment();
      ++n_jump;
      continue;
    }
    candidate[k] = true;
    state_[k] = ReferenceState::kAccepted;
    ++n_candidates;
  }

  // Re-acquisition after every reference failed the prediction test for long enough. The timer
  // runs while nothing is accepted and some reference stands rejected by the jump test (its state
  // persists over periods without fresh samples); anything accepted resets it.
  bool any_jump = false;
  for (std::size_t k = 0; k < count_; ++k) {
    any_jump = any_jump || state_[k] == ReferenceState::kJump;
  }
  if (n_candidates == 0 && any_jump) {
    if (!jump_only_) {
      jump_only_ = true;
      jump_only_since_ns_ = now_ns;
    }
    const double waited_s =
        static_cast<double>(now_ns - jump_only_since_ns_) / static_cast<double>(kNsPerS);
    if (n_jump > 0 && waited_s >= cfg_[0].reacquire_s) {
      for (std::size_t k = 0; k < count_; ++k) {
        if (state_[k] == ReferenceState::kJump && in[k].fresh) {
          candidate[k] = true;
          state_[k] = ReferenceState::kAccepted;
          ++n_candidates;
        }
      }
      counters_.reacquired.increment();
      jump_only_ = false;
    }
  } else {
    jump_only_ = false;
  }

  // Median voting with three candidates.
  Vector2 reference = predicted;
  if (n_candidates == 3) {
    const Vector2 d1 = diff(in[1].value, in[0].value);
    const Vector2 d2 = diff(in[2].value, in[0].value);
    Vector2 med_offset{median3(0.0, d1.x(), d2.x()), median3(0.0, d1.y(), d2.y())};
    reference = in[0].value + med_offset;
    if constexpr (Angular) {
      reference.x() = wrap_to_pi(reference.x());
    }
    for (std::size_t k = 0; k < count_; ++k) {
      if (dist(in[k].value, reference) > cfg_[k].vote_gate) {
        candidate[k] = false;
        state_[k] = ReferenceState::kVotedOut;
        counters_.vote_rejects.increment();
        --n_candidates;
      }
    }
  }
  for (std::size_t k = 0; k < count_; ++k) {
    if (candidate[k]) {
      last_accepted_[k] = in[k].value;
      has_accepted_[k] = true;
    }
  }
  update_pair(now_ns);
  if (n_candidates == 0) {
    return false;
  }

  // Variance-weighted fusion (offsets taken relative to the first candidate so that headings
  // near +-pi average correctly).
  std::size_t first = 0;
  while (!candidate[first]) {
    ++first;
  }
  double w_sum = 0.0;
  double info_nominal = 0.0;  // sum of 1 / sigma^2: what the candidates give at nominal
  double info_stated = 0.0;   // sum of 1 / (sigma s)^2: what their senders say they give
  Vector2 acc = Vector2::Zero();
  for (std::size_t k = 0; k < count_; ++k) {
    if (!candidate[k]) {
      continue;
    }
    const double dev = dist(in[k].value, reference);
    variance_[k] += cfg_[k].variance_gain * (dev * dev - variance_[k]);
    const double scale =
        in[k].sigma_scale > 1.0 && std::isfinite(in[k].sigma_scale) ? in[k].sigma_scale : 1.0;
    const double sigma = cfg_[k].sigma * scale;
    weight_[k] = 1.0 / (sigma * sigma + variance_[k]);
    w_sum += weight_[k];
    info_nominal += 1.0 / (cfg_[k].sigma * cfg_[k].sigma);
    info_stated += 1.0 / (sigma * sigma);
    acc += weight_[k] * diff(in[k].value, in[first].value);
  }
  information_ratio_ = info_stated < info_nominal ? info_stated / info_nominal : 1.0;
  fused = in[first].value + acc / w_sum;
  if constexpr (Angular) {
    fused.x() = wrap_to_pi(fused.x());
  }
  fused_variance = 1.0 / w_sum;
  return true;
}

template class ReferenceSet<false>;
template class ReferenceSet<true>;

}  // namespace dp::estimation
