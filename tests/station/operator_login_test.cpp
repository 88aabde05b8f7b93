// The operator station's logins: PBKDF2 password lines, the users file's checks, the rate limit
// of wrong passwords and the session table.
#include "sim_host/station/operator_login.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "tests/support/read_text.hpp"

namespace dp::station {
namespace {

constexpr std::uint32_t kFast = 1000U;  // the minimum: tests need no brute-force resistance

std::string temp_path() {
  char name[] = "/tmp/dp_users_XXXXXX";
  const int fd = ::mkstemp(name);
  EXPECT_GE(fd, 0);
  ::close(fd);
  std::remove(name);
  return name;
}

void write_file(const std::string& path, const std::string& text, mode_t mode = 0600) {
  std::ofstream(path) << text;
  ASSERT_EQ(::chmod(path.c_str(), mode), 0);
}

std::string load_error(const std::string& path) {
  try {
    (void)UserFile::load(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(OperatorLoginTest, PasswordsAreCheckedAgainstTheirHash) {
  const std::string path = temp_path();
  UserFile::set_password(path, "alice", "correct horse", kFast);
  UserFile::set_password(path, "bob", "battery staple", kFast);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777U, 0600U);
  UserFile f = UserFile::load(path);
  EXPECT_EQ(f.size(), 2U);
  EXPECT_TRUE(f.verify("alice", "correct horse"));
  EXPECT_TRUE(f.verify("bob", "battery staple"));
  EXPECT_FALSE(f.verify("alice", "battery staple"));
  EXPECT_FALSE(f.verify("alice", "correct horse "));
  EXPECT_FALSE(f.verify("mallory", "correct horse"));
  EXPECT_FALSE(f.verify("", ""));
  // A new password replaces the old line; the other user is kept.
  UserFile::set_password(path, "alice", "new one", kFast);
  f = UserFile::load(path);
  EXPECT_EQ(f.size(), 2U);
  EXPECT_FALSE(f.verify("alice", "correct horse"));
  EXPECT_TRUE(f.verify("alice", "new one"));
  EXPECT_TRUE(f.verify("bob", "battery staple"));
  // Two lines of one password differ (random salt), the password file holds no password.
  EXPECT_NE(UserFile::make_line("carol", "x", kFast), UserFile::make_line("carol", "x", kFast));
  const std::string text = test::read_text(path);
  EXPECT_EQ(text.find("new one"), std::string::npos);
  EXPECT_THROW((void)UserFile::make_line("bad name", "x", kFast), std::invalid_argument);
  EXPECT_THROW((void)UserFile::make_line("dave", "", kFast), std::invalid_argument);
  std::remove(path.c_str());
}

// The package makes the users file the service user's; root adding an operator keeps that.
TEST(OperatorLoginTest, ANewPasswordKeepsTheFilesOwner) {
  const std::string path = temp_path();
  UserFile::set_password(path, "alice", "pw", kFast);
  // As root (CI) the file is given to another user first; otherwise it stays ours.
  const uid_t owner = ::geteuid() == 0 ? 65534U : ::geteuid();
  const gid_t group = ::geteuid() == 0 ? 65534U : ::getegid();
  ASSERT_EQ(::chown(path.c_str(), owner, group), 0);
  UserFile::set_password(path, "bob", "pw2", kFast);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_uid, owner);
  EXPECT_EQ(st.st_gid, group);
  EXPECT_EQ(st.st_mode & 0777U, 0600U);
  EXPECT_EQ(UserFile::load(path).size(), 2U);
  std::remove(path.c_str());
}

TEST(OperatorLoginTest, ABadUsersFileIsRefusedWithItsLine) {
  const std::string path = temp_path();
  const std::string good = UserFile::make_line("alice", "pw", kFast);
  const std::pair<std::string, std::string> cases[] = {
      {"# header\nalice:pbkdf2-sha256:1000:00\n", ":2: expected NAME:pbkdf2-sha256"},
      {"bad name:pbkdf2-sha256:1000:0011223344556677:" + std::string(64, '0') + "\n",
       ":1: name 'bad name'"},
      {"alice:md5:1000:0011223344556677:" + std::string(64, '0') + "\n", ":1: scheme 'md5'"},
      {"alice:pbkdf2-sha256:10:0011223344556677:" + std::string(64, '0') + "\n",
       ":1: iterations '10'"},
      {"alice:pbkdf2-sha256:1000:00zz223344556677:" + std::string(64, '0') + "\n", ":1: salt"},
      {"alice:pbkdf2-sha256:1000:0011223344556677:00\n", ":1: hash is not 32 bytes"},
      {good + "\n" + good + "\n", ":2: user 'alice' is listed twice"},
  };
  for (const auto& [text, want] : cases) {
    write_file(path, text);
    const std::string why = load_error(path);
    EXPECT_NE(why.find(path + want), std::string::npos) << text << " -> " << why;
  }
  write_file(path, good + "\n", 0644);
  EXPECT_NE(load_error(path).find("mode 0644: the users file must not be readable"),
            std::string::npos);
  std::remove(path.c_str());
  EXPECT_NE(load_error(path).find("cannot read the users file"), std::string::npos);
}

TEST(OperatorLoginTest, WrongPasswordsAreRateLimitedPerAddress) {
  using C = LoginLimiter::Clock;
  LoginLimiter l;
  C::time_point t{};
  t += std::chrono::hours(1);
  for (int i = 0; i < LoginLimiter::kFreeFailures - 1; ++i) {
    EXPECT_EQ(l.wait_s("10.0.0.1", t), 0);
    l.failed("10.0.0.1", t);
    t += std::chrono::seconds(1);
  }
  EXPECT_EQ(l.wait_s("10.0.0.1", t), 0);
  l.failed("10.0.0.1", t);  // the third: 1 s
  EXPECT_EQ(l.wait_s("10.0.0.1", t), 1);
  EXPECT_EQ(l.wait_s("10.0.0.2", t), 0);  // another address is not held
  t += std::chrono::seconds(1);
  EXPECT_EQ(l.wait_s("10.0.0.1", t), 0);
  l.failed("10.0.0.1", t);  // the fourth: 2 s
  EXPECT_EQ(l.wait_s("10.0.0.1", t + std::chrono::milliseconds(500)), 2);
  t += std::chrono::seconds(2);
  for (int i = 0; i < 20; ++i) {  // doubling, capped at 5 min
    l.failed("10.0.0.1", t);
  }
  EXPECT_EQ(l.wait_s("10.0.0.1", t), 300);
  l.succeeded("10.0.0.1");
  t += std::chrono::seconds(1);
  EXPECT_EQ(l.wait_s("10.0.0.1", t), 0);
  // Over all addresses at most kAttemptsPerSecond checks a second.
  t += std::chrono::seconds(5);
  for (int i = 0; i < LoginLimiter::kAttemptsPerSecond; ++i) {
    EXPECT_EQ(l.wait_s("10.1.0." + std::to_string(i), t), 0);
  }
  EXPECT_EQ(l.wait_s("10.1.0.99", t), 1);
  EXPECT_EQ(l.wait_s("10.1.0.99", t + std::chrono::seconds(1)), 0);
  EXPECT_GE(l.refused(), 4U);
}

TEST(OperatorLoginTest, SessionsExpireAndAreBounded) {
  using C = SessionTable::Clock;
  SessionTable s;
  C::time_point t{};
  t += std::chrono::hours(10);
  const std::string a = s.open("alice", t);
  EXPECT_EQ(a.size(), 64U);
  EXPECT_EQ(s.user_of(a, t).value_or(""), "alice");
  EXPECT_FALSE(s.user_of("", t).has_value());
  EXPECT_FALSE(s.user_of(a + "0", t).has_value());
  // Use keeps it alive; an hour of idleness ends it.
  EXPECT_TRUE(s.user_of(a, t + std::chrono::minutes(50)).has_value());
  EXPECT_TRUE(s.user_of(a, t + std::chrono::minutes(100)).has_value());
  EXPECT_FALSE(s.user_of(a, t + std::chrono::minutes(161)).has_value());
  const std::string b = s.open("bob", t);
  s.close(b);
  EXPECT_FALSE(s.user_of(b, t).has_value());
  // A full table drops the least recently used session.
  const std::string first = s.open("first", t);
  for (std::size_t i = 1; i < SessionTable::kMaxSessions; ++i) {
    (void)s.open("u" + std::to_string(i), t + std::chrono::seconds(static_cast<long>(i)));
  }
  EXPECT_TRUE(s.user_of(first, t + std::chrono::seconds(40)).has_value());  // refreshed
  (void)s.open("one more", t + std::chrono::seconds(41));
  EXPECT_TRUE(s.user_of(first, t + std::chrono::seconds(42)).has_value());
}

}  // namespace
}  // namespace dp::station
