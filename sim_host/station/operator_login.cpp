#include "sim_host/station/operator_login.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/rand.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "firmware/common/hex.hpp"

namespace dp::station {
namespace {

constexpr std::size_t kSaltBytes = 16U;
constexpr std::size_t kHashBytes = 32U;
constexpr std::uint32_t kMinIterations = 1000U;

std::string to_hex(const std::vector<std::uint8_t>& b) {
  static constexpr std::string_view kHex = "0123456789abcdef";
  std::string s;
  s.reserve(2U * b.size());
  for (const std::uint8_t x : b) {
    s.push_back(kHex[x >> 4U]);
    s.push_back(kHex[x & 0xFU]);
  }
  return s;
}

bool from_hex(const std::string& s, std::vector<std::uint8_t>& out) {
  if (s.size() % 2U != 0U) {
    return false;
  }
  out.clear();
  for (std::size_t i = 0; i < s.size(); i += 2U) {
    const int hi = hex_digit(s[i]);
    const int lo = hex_digit(s[i + 1U]);
    if (hi < 0 || lo < 0) {
      return false;
    }
    out.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
  }
  return true;
}

std::vector<std::uint8_t> pbkdf2(const std::string& password, const std::vector<std::uint8_t>& salt,
                                 std::uint32_t iterations) {
  std::vector<std::uint8_t> out(kHashBytes);
  if (PKCS5_PBKDF2_HMAC(password.data(), static_cast<int>(password.size()), salt.data(),
                        static_cast<int>(salt.size()), static_cast<int>(iterations), EVP_sha256(),
                        static_cast<int>(out.size()), out.data()) != 1) {
    throw std::runtime_error("PBKDF2 failed (OpenSSL)");
  }
  return out;
}

bool valid_name(const std::string& n) {
  return !n.empty() && n.size() <= 32U && std::all_of(n.begin(), n.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.' || c == '-';
  });
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  for (const char c : s) {
    if (c == sep) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  parts.push_back(cur);
  return parts;
}

}  // namespace

UserFile UserFile::load(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw std::runtime_error(path +
                             ": cannot read the users file (create it with dp-station "
                             "passwd --users " +
                             path + " NAME)");
  }
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0U) {
    std::array<char, 8> mode{};
    (void)std::snprintf(mode.data(), mode.size(), "%04o",
                        static_cast<unsigned>(st.st_mode & 07777U));
    throw std::runtime_error(path + ": mode " + mode.data() +
                             ": the users file must not be readable by group or others "
                             "(chmod 600)");
  }
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(path + ": cannot read the users file");
  }
  UserFile f;
  std::string line;
  std::size_t n = 0U;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') {
      continue;
    }
    const std::string where = path + ":" + std::to_string(n) + ": ";
    const std::vector<std::string> p = split(line, ':');
    if (p.size() != 5U) {
      throw std::runtime_error(where + "expected NAME:pbkdf2-sha256:ITERATIONS:SALT:HASH");
    }
    OperatorAccount a;
    a.name = p[0];
    if (!valid_name(a.name)) {
      throw std::runtime_error(where + "name '" + a.name + "' is not 1-32 of [A-Za-z0-9_.-]");
    }
    if (p[1] != "pbkdf2-sha256") {
      throw std::runtime_error(where + "scheme '" + p[1] + "' is not pbkdf2-sha256");
    }
    char* end = nullptr;
    const unsigned long it = std::strtoul(p[2].c_str(), &end, 10);
    if (p[2].empty() || *end != '\0' || it < kMinIterations || it > 100'000'000UL) {
      throw std::runtime_error(where + "iterations '" + p[2] + "' is not a number in " +
                               std::to_string(kMinIterations) + "..100000000");
    }
    a.iterations = static_cast<std::uint32_t>(it);
    if (!from_hex(p[3], a.salt) || a.salt.size() < 8U) {
      throw std::runtime_error(where + "salt is not at least 8 bytes of hex");
    }
    if (!from_hex(p[4], a.hash) || a.hash.size() != kHashBytes) {
      throw std::runtime_error(where + "hash is not 32 bytes of hex");
    }
    for (const OperatorAccount& b : f.accounts_) {
      if (b.name == a.name) {
        throw std::runtime_error(where + "user '" + a.name + "' is listed twice");
      }
    }
    f.accounts_.push_back(std::move(a));
  }
  return f;
}

bool UserFile::verify(const std::string& name, const std::string& password) const {
  const OperatorAccount* found = nullptr;
  for (const OperatorAccount& a : accounts_) {
    if (a.name == name) {
      found = &a;
    }
  }
  // An unknown name costs a PBKDF2 as well: the time does not tell which names exist.
  static const std::vector<std::uint8_t> kDummySalt(kSaltBytes, 0x5AU);
  const std::vector<std::uint8_t> got =
      pbkdf2(password, found != nullptr ? found->salt : kDummySalt,
             found != nullptr ? found->iterations : kDefaultPbkdf2Iterations);
  if (found == nullptr) {
    return false;
  }
  return CRYPTO_memcmp(got.data(), found->hash.data(), kHashBytes) == 0;
}

std::string UserFile::make_line(const std::string& name, const std::string& password,
                                std::uint32_t iterations) {
  if (!valid_name(name)) {
    throw std::invalid_argument("user name '" + name + "' is not 1-32 of [A-Za-z0-9_.-]");
  }
  if (password.empty()) {
    throw std::invalid_argument("the password is empty");
  }
  if (iterations < kMinIterations) {
    throw std::invalid_argument("fewer than 1000 PBKDF2 iterations");
  }
  std::vector<std::uint8_t> salt(kSaltBytes);
  if (RAND_bytes(salt.data(), static_cast<int>(salt.size())) != 1) {
    throw std::runtime_error("no random bytes for the salt (OpenSSL RAND_bytes)");
  }
  return name + ":pbkdf2-sha256:" + std::to_string(iterations) + ":" + to_hex(salt) + ":" +
         to_hex(pbkdf2(password, salt, iterations));
}

void UserFile::set_password(const std::string& path, const std::string& name,
                            const std::string& password, std::uint32_t iterations) {
  const std::string line = make_line(name, password, iterations);
  std::vector<std::string> lines;
  {
    std::ifstream in(path);
    std::string l;
    while (in && std::getline(in, l)) {
      if (l.rfind(name + ":", 0) != 0U) {
        lines.push_back(l);
      }
    }
  }
  if (lines.empty()) {
    lines.push_back(
        "# dp-station operators (dp-station passwd); NAME:pbkdf2-sha256:ITER:SALT:HASH");
  }
  lines.push_back(line);
  const std::string tmp = path + ".new";
  const mode_t old_mask = ::umask(077);
  {
    std::ofstream out(tmp, std::ios::trunc);
    for (const std::string& l : lines) {
      out << l << '\n';
    }
    out.flush();
    if (!out) {
      (void)::umask(old_mask);
      throw std::runtime_error(tmp + ": cannot write the users file");
    }
  }
  (void)::umask(old_mask);
  // The replaced file keeps its owner: the package makes it the service user's, and root
  // running dp-station passwd must not take it from the service.
  struct stat old {};
  if (::stat(path.c_str(), &old) == 0 && ::chown(tmp.c_str(), old.st_uid, old.st_gid) != 0) {
    (void)std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot give the new users file its owner");
  }
  if (::chmod(tmp.c_str(), 0600) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(path + ": cannot replace the users file");
  }
}

int LoginLimiter::wait_s(const std::string& address, Clock::time_point now) {
  if (now - window_start_ >= std::chrono::seconds(1)) {
    window_start_ = now;
    window_attempts_ = 0;
  }
  const auto it = by_address_.find(address);
  if (it != by_address_.end() && now < it->second.not_before) {
    ++refused_;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(it->second.not_before - now);
    return static_cast<int>((left.count() + 999) / 1000);
  }
  if (window_attempts_ >= kAttemptsPerSecond) {
    ++refused_;
    return 1;
  }
  ++window_attempts_;
  return 0;
}

void LoginLimiter::failed(const std::string& address, Clock::time_point now) {
  Entry& e = by_address_[address];
  ++e.failures;
  if (e.failures >= kFreeFailures) {
    const int exponent = std::min(e.failures - kFreeFailures, 16);
    const auto lock =
        std::min<std::chrono::seconds>(std::chrono::seconds(1LL << exponent), kMaxLockout);
    e.not_before = now + lock;
  }
  // Bound the table: a scan of many addresses cannot grow it without limit.
  if (by_address_.size() > 4096U) {
    by_address_.erase(by_address_.begin());
  }
}

void LoginLimiter::succeeded(const std::string& address) {
  by_address_.erase(address);
}

std::string SessionTable::open(const std::string& user,
                               Clock::time_point now) {  // NOLINT(performance-no-automatic-move):
                                                         // the token is returned and kept
  std::array<std::uint8_t, 32> raw{};
  if (RAND_bytes(raw.data(), static_cast<int>(raw.size())) != 1) {
    throw std::runtime_error("no random bytes for a session (OpenSSL RAND_bytes)");
  }
  std::string token = to_hex(std::vector<std::uint8_t>(raw.begin(), raw.end()));
  if (sessions_.size() >= kMaxSessions) {
    auto oldest = sessions_.begin();
    for (auto it = sessions_.begin(); it != sessions_.end(); ++it) {
      if (it->second.last_used < oldest->second.last_used) {
        oldest = it;
      }
    }
    sessions_.erase(oldest);
  }
  sessions_[token] = Session{user, now, now};
  return token;
}

std::optional<std::string> SessionTable::user_of(const std::string& token, Clock::time_point now) {
  const auto it = sessions_.find(token);
  if (it == sessions_.end()) {
    return std::nullopt;
  }
  if (now - it->second.last_used > kIdle) {
    sessions_.erase(it);
    return std::nullopt;
  }
  it->second.last_used = now;
  return it->second.user;
}

void SessionTable::close(const std::string& token) {
  sessions_.erase(token);
}

}  // namespace dp::station
