#include "firmware/security/key_file.hpp"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>

#include "firmware/common/hex.hpp"

namespace dp::security {
namespace {

constexpr std::size_t kMaxKeyFile = 256U;

Status fail(KeyFileError& why, KeyFileError e) noexcept {
  why = e;
  return Status::kInvalidArgument;
}

}  // namespace

const char* to_string(KeyFileError e) noexcept {
  switch (e) {
    case KeyFileError::kNone:
      return "no error";
    case KeyFileError::kMissing:
      return "no such file (generate the keys with dpfw-keygen)";
    case KeyFileError::kUnreadable:
      return "cannot be read (permission or I/O error)";
    case KeyFileError::kNotRegular:
      return "is not a regular file";
    case KeyFileError::kTooOpen:
      return "may be read or written by group or others (chmod 600 it)";
    case KeyFileError::kMalformed:
      return "is not one line of 32 hex digits";
    case KeyFileError::kNotProvisioned:
      return "holds the all-zero key";
    case KeyFileError::kExists:
      return "exists already (--force replaces it)";
    case KeyFileError::kNoRandom:
      return "kernel random source failed";
    case KeyFileError::kWriteFailed:
      return "cannot be written";
    case KeyFileError::kPathTooLong:
      return "path too long";
  }
  return "unknown error";
}

bool key_path(const char* dir, const char* name, char* out, std::size_t cap) noexcept {
  std::size_t n = 0U;
  auto put = [&](const char* s) noexcept {
    for (; *s != '\0'; ++s) {
      if (n + 1U >= cap) {
        return false;
      }
      out[n++] = *s;
    }
    return true;
  };
  if (cap == 0U || !put(dir)) {
    return false;
  }
  if (n > 0U && out[n - 1U] != '/' && !put("/")) {
    return false;
  }
  if (!put(name)) {
    return false;
  }
  out[n] = '\0';
  return true;
}

bool parse_key_text(const char* text, std::size_t len, AuthKey& key) noexcept {
  if (len == 33U && text[32] == '\n') {
    len = 32U;
  }
  if (len != 32U) {
    return false;
  }
  AuthKey k{};
  for (std::size_t i = 0; i < 16U; ++i) {
    const int hi = dp::hex_digit(text[2U * i]);
    const int lo = dp::hex_digit(text[2U * i + 1U]);
    if (hi < 0 || lo < 0) {
      return false;
    }
    k[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  key = k;
  return true;
}

Status load_key_file(const char* path, AuthKey& key, KeyFileError& why) noexcept {
  // open(2) is declared variadic (the optional mode); nothing else here is.
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-vararg)
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    return fail(why, errno == ENOENT ? KeyFileError::kMissing : KeyFileError::kUnreadable);
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    (void)::close(fd);
    return fail(why, KeyFileError::kUnreadable);
  }
  if (!S_ISREG(st.st_mode)) {
    (void)::close(fd);
    return fail(why, KeyFileError::kNotRegular);
  }
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0U) {
    (void)::close(fd);
    return fail(why, KeyFileError::kTooOpen);
  }
  std::array<char, kMaxKeyFile + 1U> buf{};
  std::size_t len = 0U;
  while (len < buf.size()) {
    const ssize_t r = ::read(fd, buf.data() + len, buf.size() - len);
    if (r < 0) {
      if (errno == EINTR) {
        continue;
      }
      (void)::close(fd);
      return fail(why, KeyFileError::kUnreadable);
    }
    if (r == 0) {
      break;
    }
    len += static_cast<std::size_t>(r);
  }
  (void)::close(fd);
  AuthKey k{};
  if (len > kMaxKeyFile || !parse_key_text(buf.data(), len, k)) {
    return fail(why, KeyFileError::kMalformed);
  }
  if (!key_provisioned(k)) {
    return fail(why, KeyFileError::kNotProvisioned);
  }
  key = k;
  why = KeyFileError::kNone;
  return Status::kOk;
}

Status load_key_in(const char* dir, const char* name, AuthKey& key, KeyFileError& why, char* path,
                   std::size_t cap) noexcept {
  if (!key_path(dir, name, path, cap)) {
    if (cap > 0U) {
      path[0] = '\0';
    }
    return fail(why, KeyFileError::kPathTooLong);
  }
  return load_key_file(path, key, why);
}

Status generate_key_file(const char* path, bool overwrite, KeyFileError& why) noexcept {
  AuthKey k{};
  do {
    std::size_t got = 0U;
    while (got < k.size()) {
      const ssize_t r = ::getrandom(k.data() + got, k.size() - got, 0U);
      if (r < 0) {
        if (errno == EINTR) {
          continue;
        }
        return fail(why, KeyFileError::kNoRandom);
      }
      got += static_cast<std::size_t>(r);
    }
  } while (!key_provisioned(k));
  std::array<char, 33> text{};
  constexpr std::array<char, 16> kHex{'0', '1', '2', '3', '4', '5', '6', '7',
                                      '8', '9', 'a', 'b', 'c', 'd', 'e', 'f'};
  for (std::size_t i = 0; i < k.size(); ++i) {
    text[2U * i] = kHex[k[i] >> 4U];
    text[2U * i + 1U] = kHex[k[i] & 0x0FU];
  }
  text[32] = '\n';
  if (overwrite) {
    (void)::unlink(path);  // a new inode: the old file's mode cannot leak into the new key
  }
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-vararg): open(2) takes the mode as a vararg
  const int fd = ::open(path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (fd < 0) {
    return fail(why, errno == EEXIST ? KeyFileError::kExists : KeyFileError::kWriteFailed);
  }
  // The umask may only have narrowed 0600; make it exact.
  bool ok = ::fchmod(fd, 0600) == 0;
  ok = ok && ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ok = ok && ::fsync(fd) == 0;
  ok = (::close(fd) == 0) && ok;
  if (!ok) {
    (void)::unlink(path);
    return fail(why, KeyFileError::kWriteFailed);
  }
  why = KeyFileError::kNone;
  return Status::kOk;
}

}  // namespace dp::security
