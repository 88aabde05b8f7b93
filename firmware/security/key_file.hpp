// Key files of the authenticated control bus (issue 16). One 128-bit key per sender, as 32 hex
// digits on one line, in a file only its owner may read or write (mode 0600 or 0400, like ssh's
// private keys): `operator.key` (operator panel -> dpfw) and `dpfw.key` (dpfw -> thruster
// drives) in the key directory, /etc/dpfw/keys by default. Keys are made on the ship, at
// install or by `dpfw-keygen`, and never stored in the repository. Start-up only (POSIX file
// calls, no heap).
#pragma once

#include <cstdint>

#include "firmware/security/frame_auth.hpp"
#include "hal/base/status.hpp"

namespace dp::security {

inline constexpr const char* kDefaultKeyDir = "/etc/dpfw/keys";
inline constexpr const char* kOperatorKeyName = "operator.key";
inline constexpr const char* kDpfwKeyName = "dpfw.key";

enum class KeyFileError : std::uint8_t {
  kNone,
  kMissing,         ///< no such file
  kUnreadable,      ///< open or read failed (permission, I/O)
  kNotRegular,      ///< not a regular file
  kTooOpen,         ///< group or others may read or write it
  kMalformed,       ///< not 32 hex digits on one line
  kNotProvisioned,  ///< the all-zero key
  kExists,          ///< generate: the file exists and overwrite was not asked
  kNoRandom,        ///< generate: the kernel's random source failed
  kWriteFailed,     ///< generate: create, write or sync failed
  kPathTooLong,
};

/// What went wrong, for the refusal message. O(1).
[[nodiscard]] const char* to_string(KeyFileError e) noexcept;

/// Joins `dir` and `name` into `out` (capacity `cap`). false if it does not fit. O(length).
[[nodiscard]] bool key_path(const char* dir, const char* name, char* out, std::size_t cap) noexcept;

/// Reads the key at `path`. On failure `key` is untouched and `why` says why. O(file size),
/// files above 256 bytes are malformed.
[[nodiscard]] Status load_key_file(const char* path, AuthKey& key, KeyFileError& why) noexcept;

/// The key `name` in directory `dir`: key_path() into `path` (capacity `cap`, kept for the
/// caller's message) and load_key_file(). kPathTooLong if the path does not fit. O(file size).
[[nodiscard]] Status load_key_in(const char* dir, const char* name, AuthKey& key, KeyFileError& why,
                                 char* path, std::size_t cap) noexcept;

/// Writes a new random key (getrandom) to `path` with mode 0600, replacing an existing file only
/// if `overwrite`. O(1).
[[nodiscard]] Status generate_key_file(const char* path, bool overwrite,
                                       KeyFileError& why) noexcept;

/// Parses 32 hex digits (an optional final newline) into a key. O(len).
[[nodiscard]] bool parse_key_text(const char* text, std::size_t len, AuthKey& key) noexcept;

}  // namespace dp::security
