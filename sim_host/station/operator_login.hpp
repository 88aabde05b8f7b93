// Who may command from the operator station: the users file (created at install with
// `dp-station passwd`, never in the repository), password checks, login rate limiting and
// sessions. A viewer without a login sees everything and commands nothing.
//
// Users file: one line per operator, `NAME:pbkdf2-sha256:ITERATIONS:SALT_HEX:HASH_HEX`
// (PBKDF2-HMAC-SHA256, RFC 8018, from OpenSSL; 16-byte random salt, 32-byte hash). '#' starts a
// comment line. The file must not be readable by group or others (as ssh insists for its keys).
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dp::station {

/// OWASP's 2023 figure for PBKDF2-HMAC-SHA256 is 600 000 iterations; a login costs about
/// 0.3 s of one core at that, which the rate limit below bounds.
inline constexpr std::uint32_t kDefaultPbkdf2Iterations = 600'000U;

struct OperatorAccount {
  std::string name;
  std::uint32_t iterations{0U};
  std::vector<std::uint8_t> salt;
  std::vector<std::uint8_t> hash;
};

class UserFile {
 public:
  /// Reads and checks the file. Throws std::runtime_error naming FILE:LINE and the reason (bad
  /// field, duplicate name), or the file's permissions if group or others may read it.
  [[nodiscard]] static UserFile load(const std::string& path);
  /// True if `name` exists and `password` is its password (constant-time compare; an unknown
  /// name costs the same PBKDF2 as a known one). O(iterations).
  [[nodiscard]] bool verify(const std::string& name, const std::string& password) const;
  [[nodiscard]] std::size_t size() const noexcept { return accounts_.size(); }

  /// The line for an account with a fresh salt. Names: 1-32 of [A-Za-z0-9_.-]. Throws
  /// std::invalid_argument for a bad name or an empty password.
  [[nodiscard]] static std::string make_line(const std::string& name, const std::string& password,
                                             std::uint32_t iterations = kDefaultPbkdf2Iterations);
  /// Adds or replaces `name` in the file at `path` (created with mode 0600 if absent), writing a
  /// new file and renaming it over the old one, with the old one's owner. Throws
  /// std::runtime_error on an I/O error.
  static void set_password(const std::string& path, const std::string& name,
                           const std::string& password,
                           std::uint32_t iterations = kDefaultPbkdf2Iterations);

 private:
  std::vector<OperatorAccount> accounts_;
};

/// Login attempts per client address: after kFreeFailures failures in a row the next attempt
/// waits 2^(n - kFreeFailures) s (at most kMaxLockout); a success clears the address. Also at
/// most kAttemptsPerSecond checks a second over all addresses (PBKDF2 costs CPU).
class LoginLimiter {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr int kFreeFailures = 3;
  static constexpr std::chrono::seconds kMaxLockout{300};
  static constexpr int kAttemptsPerSecond = 4;

  /// 0 if an attempt from `address` may be checked now, else the seconds to wait. O(log n).
  [[nodiscard]] int wait_s(const std::string& address, Clock::time_point now);
  void failed(const std::string& address, Clock::time_point now);
  void succeeded(const std::string& address);
  [[nodiscard]] std::uint64_t refused() const noexcept { return refused_; }

 private:
  struct Entry {
    int failures{0};
    Clock::time_point not_before{};
  };
  std::map<std::string, Entry> by_address_;
  Clock::time_point window_start_{};
  int window_attempts_{0};
  std::uint64_t refused_{0U};
};

/// Logged-in operators: a random 256-bit token per session (the cookie), ended by logout,
/// idleness (kIdle) or the table being full (the oldest goes).
class SessionTable {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::minutes kIdle{60};
  static constexpr std::size_t kMaxSessions = 32U;

  [[nodiscard]] std::string open(const std::string& user, Clock::time_point now);
  /// The user of a live session (and refreshes it), or nothing. O(log n).
  [[nodiscard]] std::optional<std::string> user_of(const std::string& token, Clock::time_point now);
  void close(const std::string& token);

 private:
  struct Session {
    std::string user;
    Clock::time_point last_used;
    Clock::time_point opened;
  };
  std::map<std::string, Session> sessions_;
};

}  // namespace dp::station
