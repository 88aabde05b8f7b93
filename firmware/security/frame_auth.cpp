#include "firmware/security/frame_auth.hpp"

namespace dp::security {
namespace {

constexpr std::uint64_t kAheadLimitMs = 1000U;
constexpr std::size_t kMacInputMax = 4U + 1U + hal::kCanMaxDlc + 8U;

void put_le(std::uint8_t* p, std::uint64_t v, std::size_t bytes) noexcept {
  for (std::size_t i = 0; i < bytes; ++i) {
    p[i] = static_cast<std::uint8_t>(v >> (8U * i));
  }
}

std::uint32_t get_le32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8U) |
         (static_cast<std::uint32_t>(p[2]) << 16U) | (static_cast<std::uint32_t>(p[3]) << 24U);
}

bool securable(const hal::CanFrame& data) noexcept {
  return !data.extended && data.id < kAuthIdOffset && data.dlc <= hal::kCanMaxDlc;
}

}  // namespace

bool key_provisioned(const AuthKey& key) noexcept {
  for (const std::uint8_t b : key) {
    if (b != 0U) {
      return true;
    }
  }
  return false;
}

std::uint64_t auth_tag(const AuthKey& key, const hal::CanFrame& data,
                       std::uint64_t freshness_ms) noexcept {
  std::array<std::uint8_t, kMacInputMax> m{};
  const std::size_t dlc = data.dlc <= hal::kCanMaxDlc ? data.dlc : hal::kCanMaxDlc;
  put_le(m.data(), data.id, 4U);
  m[4] = static_cast<std::uint8_t>(dlc);
  for (std::size_t i = 0; i < dlc; ++i) {
    m[5U + i] = data.data[i];
  }
  put_le(m.data() + 5U + dlc, freshness_ms, 8U);
  return siphash24(key, m.data(), 5U + dlc + 8U);
}

std::uint64_t expand_freshness(std::uint32_t low, std::uint64_t now_ms) noexcept {
  constexpr std::uint64_t kSpan = std::uint64_t{1} << 32U;
  const std::uint64_t base = (now_ms & ~(kSpan - 1U)) | low;
  // The candidates base - 2^32, base, base + 2^32: take the one nearest now.
  std::uint64_t best = base;
  std::uint64_t best_dist = base > now_ms ? base - now_ms : now_ms - base;
  if (base >= kSpan) {
    const std::uint64_t below = base - kSpan;
    const std::uint64_t d = now_ms - below;  // below < now always
    if (d < best_dist) {
      best = below;
      best_dist = d;
    }
  }
  const std::uint64_t above = base + kSpan;
  if (above > base && above - now_ms < best_dist) {
    best = above;
  }
  return best;
}

// ---- signer ----

Status AuthSigner::init(const AuthKey& key) noexcept {
  if (!key_provisioned(key)) {
    return Status::kInvalidArgument;
  }
  key_ = key;
  initialised_ = true;
  return Status::kOk;
}

Status AuthSigner::sign(const hal::CanFrame& data, TimeNs clock_ns, hal::CanFrame& auth) noexcept {
  if (!initialised_ || !securable(data)) {
    return Status::kInvalidArgument;
  }
  const std::uint64_t now_ms = freshness_ms_of(clock_ns);
  const std::uint64_t f = now_ms > last_ms_ ? now_ms : last_ms_ + 1U;
  if (f > now_ms + kAheadLimitMs) {
    ahead_.increment();
  }
  last_ms_ = f;
  const std::uint64_t tag = auth_tag(key_, data, f);
  auth = hal::CanFrame{};
  auth.id = data.id + kAuthIdOffset;
  auth.extended = false;
  auth.dlc = kAuthFrameDlc;
  put_le(auth.data.data(), f & 0xFFFF'FFFFU, 4U);
  put_le(auth.data.data() + 4U, tag & 0xFFFF'FFFFU, 4U);
  return Status::kOk;
}

// ---- verifier ----

Status AuthVerifier::init(const AuthKey& key, std::span<const std::uint32_t> data_ids,
                          const AuthVerifierConfig& config) noexcept {
  if (!key_provisioned(key) || data_ids.empty() || data_ids.size() > kMaxAuthStreams ||
      config.window_ms <= 0 || config.pair_timeout_ns <= 0 || config.fresh_pair_ns <= 0 ||
      config.fresh_pair_ns > config.pair_timeout_ns) {
    return Status::kInvalidArgument;
  }
  for (std::size_t i = 0; i < data_ids.size(); ++i) {
    if (data_ids[i] >= kAuthIdOffset) {
      return Status::kInvalidArgument;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (data_ids[j] == data_ids[i]) {
        return Status::kInvalidArgument;
      }
    }
  }
  key_ = key;
  config_ = config;
  streams_ = {};
  for (std::size_t i = 0; i < data_ids.size(); ++i) {
    streams_[i].data_id = data_ids[i];
  }
  count_ = data_ids.size();
  rejections_ = 0U;
  initialised_ = true;
  return Status::kOk;
}

std::size_t AuthVerifier::stream_of(std::uint32_t data_id) const noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    if (streams_[i].data_id == data_id) {
      return i;
    }
  }
  return count_;
}

AuthVerdict AuthVerifier::on_frame(const hal::CanRxFrame& rx, TimeNs clock_ns,
                                   hal::CanRxFrame& out) noexcept {
  if (!initialised_ || rx.frame.extended) {
    return AuthVerdict::kNotSecured;  // every secured identifier is a standard one
  }
  const std::uint32_t id = rx.frame.id;
  if (id < kAuthIdOffset) {
    const std::size_t k = stream_of(id);
    return k < count_ ? on_data(k, rx, out) : AuthVerdict::kNotSecured;
  }
  const std::size_t k = stream_of(id - kAuthIdOffset);
  return k < count_ ? on_auth(k, rx, clock_ns, out) : AuthVerdict::kNotSecured;
}

bool AuthVerifier::admit(hal::CanRxFrame& rx, TimeNs clock_ns) noexcept {
  hal::CanRxFrame verified{};
  switch (on_frame(rx, clock_ns, verified)) {
    case AuthVerdict::kNotSecured:
      return true;
    case AuthVerdict::kAuthentic:
      rx = verified;
      return true;
    case AuthVerdict::kHeld:
    case AuthVerdict::kRejected:
      return false;
  }
  return false;
}

AuthVerdict AuthVerifier::on_data(std::size_t index, const hal::CanRxFrame& rx,
                                  hal::CanRxFrame& out) noexcept {
  Stream& s = streams_[index];
  s.counters.data_frames.increment();
  // Its authenticator came first (a reordering path): verified now, and not held.
  if (s.held_auth.used && static_cast<std::uint32_t>(auth_tag(
                              key_, rx.frame, s.held_auth.freshness_ms)) == s.held_auth.mac) {
    s.held_auth.used = false;
    if (s.held_auth.freshness_ms <= s.last_ms) {
      (void)reject(index, s.counters.replayed);
      unpaired(index, s.counters.unauthenticated);  // its only authenticator was a replay
      return AuthVerdict::kRejected;
    }
    s.counters.reordered.increment();
    return accept(index, rx, s.held_auth.freshness_ms, out);
  }
  // Keep the newest kPendingPerStream frames; the oldest one makes room (and was never
  // authenticated: a burst of forged data frames cannot grow the queue).
  Held* slot = nullptr;
  for (Held& h : s.held) {
    if (!h.used) {
      slot = &h;
      break;
    }
  }
  if (slot == nullptr) {
    slot = &s.held[0];
    for (Held& h : s.held) {
      if (h.rx.timestamp_ns < slot->rx.timestamp_ns) {
        slot = &h;
      }
    }
    unpaired(index, s.counters.unauthenticated);
  }
  slot->used = true;
  slot->rx = rx;
  return AuthVerdict::kHeld;
}

AuthVerdict AuthVerifier::reject(std::size_t index, EventCounter& counter) noexcept {
  counter.increment();
  rejections_ |= std::uint32_t{1U} << index;
  return AuthVerdict::kRejected;
}

void AuthVerifier::unpaired(std::size_t index, EventCounter& counter) noexcept {
  counter.increment();
  Stream& s = streams_[index];
  if (++s.unpaired_run >= kUnpairedRunToFlag) {
    if (s.unpaired_run == kUnpairedRunToFlag) {
      s.counters.unpaired_flags.increment();
    }
    rejections_ |= std::uint32_t{1U} << index;
  }
}

AuthVerdict AuthVerifier::accept(std::size_t index, const hal::CanRxFrame& rx, std::uint64_t f,
                                 hal::CanRxFrame& out) noexcept {
  Stream& s = streams_[index];
  s.last_ms = f;
  out = rx;
  // Frames held from before the authentic one will never be authenticated: drop them now.
  for (Held& h : s.held) {
    if (h.used && h.rx.timestamp_ns < out.timestamp_ns) {
      h.used = false;
      unpaired(index, s.counters.unauthenticated);
    }
  }
  s.unpaired_run = 0U;
  s.counters.authentic.increment();
  return AuthVerdict::kAuthentic;
}

AuthVerdict AuthVerifier::on_auth(std::size_t index, const hal::CanRxFrame& rx, TimeNs clock_ns,
                                  hal::CanRxFrame& out) noexcept {
  Stream& s = streams_[index];
  s.counters.auth_frames.increment();
  if (rx.frame.dlc != kAuthFrameDlc) {
    return reject(index, s.counters.wrong_length);
  }
  const std::uint64_t now_ms = freshness_ms_of(clock_ns);
  const std::uint64_t f = expand_freshness(get_le32(rx.frame.data.data()), now_ms);
  const std::uint64_t dist = f > now_ms ? f - now_ms : now_ms - f;
  if (dist > static_cast<std::uint64_t>(config_.window_ms)) {
    return reject(index, s.counters.stale);
  }
  const std::uint32_t mac = get_le32(rx.frame.data.data() + 4U);
  bool fresh_held = false;  // a data frame this authenticator should have matched
  Held* match = nullptr;
  for (Held& h : s.held) {
    if (!h.used) {
      continue;
    }
    fresh_held = fresh_held || rx.timestamp_ns - h.rx.timestamp_ns <= config_.fresh_pair_ns;
    // Every held frame is checked (no early exit), so the time taken says nothing about which.
    const bool ok = static_cast<std::uint32_t>(auth_tag(key_, h.rx.frame, f)) == mac;
    // The oldest match: a sender's frames of one identifier pair in order, also when its data
    // frames win arbitration over its authenticators (D1 D2 A1 A2 on the bus).
    if (ok && (match == nullptr || h.rx.timestamp_ns < match->rx.timestamp_ns)) {
      match = &h;
    }
  }
  if (match == nullptr) {
    if (fresh_held) {
      return reject(index, s.counters.mac_mismatch);
    }
    // Nothing held that it should have matched: its data frame was lost, or is still to come
    // (a reordered pair). One is kept; an older one kept is an orphan now.
    if (s.held_auth.used) {
      unpaired(index, s.counters.orphan);
    }
    s.held_auth = HeldAuth{true, rx.timestamp_ns, f, mac};
    return AuthVerdict::kHeld;
  }
  if (f <= s.last_ms) {
    return reject(index, s.counters.replayed);  // the held frame stays, and times out
  }
  match->used = false;
  return accept(index, match->rx, f, out);
}

void AuthVerifier::poll(TimeNs now_ns) noexcept {
  for (std::size_t k = 0; k < count_; ++k) {
    Stream& s = streams_[k];
    for (Held& h : s.held) {
      if (h.used && now_ns - h.rx.timestamp_ns > config_.pair_timeout_ns) {
        h.used = false;
        unpaired(k, s.counters.unauthenticated);
      }
    }
    if (s.held_auth.used && now_ns - s.held_auth.rx_ns > config_.pair_timeout_ns) {
      s.held_auth.used = false;
      unpaired(k, s.counters.orphan);
    }
  }
}

std::uint32_t AuthVerifier::take_rejections() noexcept {
  const std::uint32_t r = rejections_;
  rejections_ = 0U;
  return r;
}

std::size_t AuthVerifier::pending() const noexcept {
  std::size_t n = 0U;
  for (std::size_t k = 0; k < count_; ++k) {
    for (const Held& h : streams_[k].held) {
      n += h.used ? 1U : 0U;
    }
  }
  return n;
}

std::size_t AuthVerifier::pending_authenticators() const noexcept {
  std::size_t n = 0U;
  for (std::size_t k = 0; k < count_; ++k) {
    n += streams_[k].held_auth.used ? 1U : 0U;
  }
  return n;
}

}  // namespace dp::security
